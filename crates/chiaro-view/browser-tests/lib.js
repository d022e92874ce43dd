// Shared by the browser tests and the benchmark: start `chiaro view`, open
// its page in headless Chromium (the system's, through playwright-core),
// wait for frames, run `chiaro render`, compare images.

import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, mkdirSync, writeFileSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
export const ROOT = join(here, '..', '..', '..');
export const CHIARO = process.env.CHIARO ?? join(ROOT, 'target', 'release', 'chiaro');
export const ARTEFACTS = join(here, 'artefacts');
mkdirSync(ARTEFACTS, { recursive: true });

// `chiaro view ARGS` on a free port; resolves with { url, process, stop() }.
export function startViewer(args = []) {
  return new Promise((resolve, reject) => {
    const child = spawn(CHIARO, ['view', '--port', '0', ...args], { stdio: ['ignore', 'pipe', 'inherit'] });
  process.on('exit', () => child.kill('SIGKILL'));
    let out = '';
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/open (http:\/\/\S+)/);
      if (m) resolve({ url: m[1], process: child, stop: () => stopViewer(child) });
    });
    child.on('exit', (code) => reject(new Error(`chiaro view exited with ${code}: ${out}`)));
  });
}

function stopViewer(child) {
  return new Promise((resolve) => {
    child.removeAllListeners('exit');
    child.on('exit', (code, signal) => resolve({ code, signal }));
    child.kill('SIGINT');
  });
}

export async function launch() {
  const profile = mkdtempSync(join(tmpdir(), 'chiaro-view-profile-'));
  // A persistent context is how playwright takes a fresh --user-data-dir.
  return chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
    deviceScaleFactor: 1,
    viewport: { width: 960, height: 422 },
  });
}

// A page of `url` whose canvas is `width` × `height` CSS pixels (device pixel ratio 1), after its first still.
export async function openPage(browser, url, width = 640, height = 400) {
  const page = await browser.newPage();
  await page.setViewportSize({ width: width + 320, height: height + 22 });
  page.on('pageerror', (e) => console.error('page error:', e));
  await page.goto(url);
  await page.waitForFunction(() => window.chiaro && window.chiaro.stills > 0 && window.chiaro.frame?.still);
  await waitStill(page);
  return page;
}

// Waits until the latest change is shown in a still frame; returns the still count.
export async function waitStill(page, timeout = 20000) {
  try {
    await page.waitForFunction(() => {
      const c = window.chiaro, f = c?.frame;
      return f && f.still && f.seq === c.lastSent && c.stills > 0;
    }, null, { timeout, polling: 50 });
  } catch (e) {
    const seen = await page.evaluate(() => JSON.stringify({ frame: window.chiaro?.frame, sent: window.chiaro?.lastSent, errors: window.chiaro?.errors, status: document.getElementById('status').textContent }));
    throw new Error(`no still of the latest change: ${seen}`);
  }
  return page.evaluate(() => window.chiaro.stills);
}

// The still PNG the page last received, decoded to { width, height, data (RGBA) } by the browser.
export async function stillPixels(page) {
  return page.evaluate(async () => {
    const bytes = Uint8Array.from(atob(await window.chiaro.stillPng()), (c) => c.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
    const c = new OffscreenCanvas(bitmap.width, bitmap.height);
    const g = c.getContext('2d');
    g.drawImage(bitmap, 0, 0);
    return { width: bitmap.width, height: bitmap.height, data: Array.from(g.getImageData(0, 0, bitmap.width, bitmap.height).data) };
  });
}

// The canvas as the user sees it (RGBA).
export async function canvasPixels(page) {
  return page.evaluate(() => {
    const c = document.getElementById('view');
    const g = c.getContext('2d');
    return { width: c.width, height: c.height, data: Array.from(g.getImageData(0, 0, c.width, c.height).data) };
  });
}

// Decodes a PNG file with the browser (no image library needed in node).
export async function pngFilePixels(page, path) {
  const b64 = readFileSync(path).toString('base64');
  return page.evaluate(async (text) => {
    const bytes = Uint8Array.from(atob(text), (c) => c.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
    const c = new OffscreenCanvas(bitmap.width, bitmap.height);
    const g = c.getContext('2d');
    g.drawImage(bitmap, 0, 0);
    return { width: bitmap.width, height: bitmap.height, data: Array.from(g.getImageData(0, 0, bitmap.width, bitmap.height).data) };
  }, b64);
}

// `chiaro render SCENE -o OUT` with extra arguments.
export function render(scene, out, extra = []) {
  execFileSync(CHIARO, ['render', ...(scene ? [scene] : []), '-o', out, ...extra], { stdio: 'pipe' });
  return out;
}

// Mean absolute difference per channel (RGB) and the largest, of two same-size images.
export function difference(a, b) {
  if (a.width !== b.width || a.height !== b.height) throw new Error(`sizes differ: ${a.width}×${a.height} vs ${b.width}×${b.height}`);
  let sum = 0, max = 0, n = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    for (let k = 0; k < 3; k++) {
      const d = Math.abs(a.data[i + k] - b.data[i + k]);
      sum += d;
      max = Math.max(max, d);
      n++;
    }
  }
  return { mean: sum / n, max };
}

export function scratch() {
  return mkdtempSync(join(tmpdir(), 'chiaro-view-test-'));
}

export function writeScene(dir, name, text) {
  const path = join(dir, name);
  writeFileSync(path, text);
  return path;
}
