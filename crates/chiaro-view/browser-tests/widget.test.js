// chiaro.Viewer's page side (python/chiaro/widget.js, an anywidget module)
// in headless Chromium, with a stand-in for the widget model: it shows the
// kernel's PNG frames, and turns drags, shift-drags, the wheel and the
// sliders into the messages the kernel handles (python/tests/test_widget.py),
// with a "rest" once the pointer rests.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { readFileSync } from 'node:fs';
import { ROOT, ARTEFACTS, launch, render, scratch } from './lib.js';

let browser, page;

before(async () => {
  const dir = scratch();
  const frames = ['a', 'b'].map((name, k) =>
    [...readFileSync(render(null, join(dir, `${name}.png`), ['--width', String(64 * (k + 1)), '--height', '36', '--set', 'image.samples=1']))]);
  const module = readFileSync(join(ROOT, 'python', 'chiaro', 'widget.js'), 'utf8');
  browser = await launch();
  page = await browser.newPage();
  await page.setViewportSize({ width: 800, height: 600 });
  await page.setContent('<div id="root"></div>');
  await page.evaluate(async ([module, frames]) => {
    // The model as anywidget hands it over: get, on('change:…'), send; Bytes arrive as a DataView.
    const bytes = (a) => new DataView(new Uint8Array(a).buffer);
    const state = {
      frame: bytes(frames[0]), still: true,
      controls: { size: [128, 72], shading: 'phong', materials: { m: { ka: 0.2, kd: 0.7, ks: 0.3, shininess: 30 } }, lights: [{ type: 'ambient', intensity: 0.1 }, { type: 'point', intensity: 0.9 }] },
    };
    const handlers = {};
    window.sent = [];
    window.model = {
      get: (key) => state[key],
      on: (event, f) => { handlers[event] = f; },
      send: (message) => window.sent.push(message),
    };
    window.showFrame = (k, still) => { state.frame = bytes(frames[k]); state.still = still; handlers['change:frame'](); };
    const widget = (await import(`data:text/javascript;base64,${btoa(module)}`)).default;
    widget.render({ model: window.model, el: document.getElementById('root') });
  }, [module, frames]);
});

after(async () => {
  await page?.screenshot({ path: join(ARTEFACTS, 'notebook-widget.png') });
  await browser?.close();
});

const sent = () => page.evaluate(() => window.sent.splice(0));
const settle = () => page.waitForTimeout(300);
const imageSize = () => page.evaluate(async () => {
  const img = document.querySelector('img.chiaro-frame');
  await img.decode();
  return [img.naturalWidth, img.naturalHeight];
});

test('it shows the frame the kernel sent, and the next one, at the still\'s size', async () => {
  assert.deepEqual(await imageSize(), [64, 36]);
  await page.evaluate(() => window.showFrame(1, false));
  assert.deepEqual(await imageSize(), [128, 36]);
  const shown = await page.locator('img.chiaro-frame').boundingBox();
  assert.deepEqual([shown.width, shown.height], [128, 72], 'a draft is shown as large as the still');
  assert.equal(await page.evaluate(() => document.querySelector('img.chiaro-frame').dataset.still), 'false');
});

test('a drag sends orbits that add up to it, then rest', async () => {
  const box = await page.locator('img.chiaro-frame').boundingBox();
  const [x, y] = [box.x + box.width / 2, box.y + box.height / 2];
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 5; k++) await page.mouse.move(x + 6 * k, y - 2 * k);
  await page.mouse.up();
  await settle();
  const messages = await sent();
  const orbits = messages.filter((m) => m.type === 'orbit');
  assert.ok(orbits.length >= 2, JSON.stringify(messages));
  assert.deepEqual([orbits.reduce((s, m) => s + m.dx, 0), orbits.reduce((s, m) => s + m.dy, 0)], [30, -10]);
  assert.deepEqual(messages.at(-1), { type: 'rest' });
  assert.equal(messages.filter((m) => m.type === 'rest').length, 1, 'one rest, after the last move');
});

test('shift-drag pans, the wheel zooms', async () => {
  const box = await page.locator('img.chiaro-frame').boundingBox();
  const [x, y] = [box.x + box.width / 2, box.y + box.height / 2];
  await page.keyboard.down('Shift');
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x + 8, y);
  await page.mouse.up();
  await page.keyboard.up('Shift');
  await page.mouse.wheel(0, -100);
  await settle();
  const messages = await sent();
  assert.deepEqual(messages.filter((m) => m.type === 'pan'), [{ type: 'pan', dx: 8, dy: 0 }]);
  assert.deepEqual(messages.filter((m) => m.type === 'zoom'), [{ type: 'zoom', steps: 1 }]);
  assert.equal(messages.at(-1).type, 'rest');
});

test('the sliders and the shading send their changes', async () => {
  await page.evaluate(() => {
    const set = (input, value) => { input.value = value; input.dispatchEvent(new Event('input', { bubbles: true })); };
    const sliders = [...document.querySelectorAll('.chiaro-panel input[type=range]')];
    set(sliders[2], 0.8); // the material's Ks
    set(sliders.at(-1), 1.5); // the point light
    const shading = document.querySelector('.chiaro-panel select');
    shading.value = 'flat';
    shading.dispatchEvent(new Event('change'));
  });
  await settle();
  const messages = await sent();
  assert.deepEqual(messages.slice(0, 3), [
    { type: 'material', name: 'm', key: 'ks', value: 0.8 },
    { type: 'light', index: 1, value: 1.5 },
    { type: 'shading', value: 'flat' },
  ]);
  assert.deepEqual(messages.at(-1), { type: 'rest' });
});
