// A benchmark of the page itself (not a test): headless Chromium at a
// 1280 × 720 canvas, a scripted mouse drag orbiting for 3 s (a move every
// 16 ms), then the page's own counters (window.chiaro.stats: frames,
// event-to-frame latency including the browser's decode) and the still's delay,
// with the server's size, render and encode time of the moving frames shown.
//
//   node bench.js [SCENE | MODEL ...]     (default: the demo)

import { startViewer, launch, openPage, waitStill } from './lib.js';

const DRAG_MS = 3000, STEP_MS = 16, STEP_PX = 2;

const viewer = await startViewer(process.argv.slice(2));
const browser = await launch();
try {
  const page = await openPage(browser, viewer.url, 1280, 720);
  const box = await page.locator('#overlay').boundingBox();
  const [x0, y0] = [box.x + 300, box.y + 360];
  const frames0 = await page.evaluate(() => window.chiaro.stats.frames);
  // The server's figures of each moving frame shown (its header), collected in the page.
  await page.evaluate(() => {
    window.benchFrames = [];
    addEventListener('chiaro-frame', (e) => e.detail.still || window.benchFrames.push(e.detail));
  });
  // Browser input as a mouse gives it: a move every 16 ms on the clock,
  // each dispatched without waiting for the one before to be handled (a
  // driver round trip per move would set the rate instead of the mouse).
  const cdp = await page.context().newCDPSession(page);
  const mouse = (type, x, extra = {}) => cdp.send('Input.dispatchMouseEvent', { type, x, y: y0, button: 'left', ...extra });
  await mouse('mouseMoved', x0, { button: 'none' });
  await mouse('mousePressed', x0, { clickCount: 1 });
  const start = Date.now();
  const moves = [];
  for (let k = 1; Date.now() - start < DRAG_MS; k++) {
    moves.push(mouse('mouseMoved', x0 + k * STEP_PX, { buttons: 1 }));
    await new Promise((r) => setTimeout(r, start + k * STEP_MS - Date.now()));
  }
  await Promise.all(moves);
  await mouse('mouseReleased', x0 + moves.length * STEP_PX, { clickCount: 1 });
  const dragMs = Date.now() - start;
  const moving = await page.evaluate(() => ({ ...window.chiaro.stats }));
  const server = await page.evaluate(() => {
    const fs = window.benchFrames, mean = (k) => fs.reduce((s, f) => s + f[k], 0) / fs.length;
    return { width: mean('width'), render_ms: mean('render_ms'), encode_ms: mean('encode_ms') };
  });
  const released = Date.now();
  await waitStill(page);
  const stillMs = Date.now() - released;
  console.log(JSON.stringify({
    fps_orbiting: ((moving.frames - frames0) / dragMs) * 1000,
    median_latency_ms: moving.median_latency_ms,
    last_latency_ms: moving.last_latency_ms,
    still_after_release_ms: stillMs,
    moving_frames_shown: { mean_width_px: server.width, mean_render_ms: server.render_ms, mean_encode_ms: server.encode_ms },
  }));
} finally {
  await browser.close();
  await viewer.stop();
}
