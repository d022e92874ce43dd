// chiaro view in headless Chromium: the page against `chiaro render` of the
// same state, orbiting by a drag, Ks, flat shading, a section's cap, the
// saved TOML, picking, the wheel, a light's handle, trackball and
// turntable, touch (a finger orbits, two pinch) and the keyboard.
// Screenshots go to artefacts/ (git-ignored).

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { existsSync } from 'node:fs';
import {
  ARTEFACTS, startViewer, launch, openPage, waitStill, stillPixels, canvasPixels, pngFilePixels, render, difference, scratch, writeScene,
} from './lib.js';

const SPHERE = `
[image]
width = 320
height = 240
samples = 4
output = "srgb"

[camera]
eye = [0.0, 0.0, 4.0]
target = [0.0, 0.0, 0.0]
fov = 40.0

[[lights]]
type = "ambient"
intensity = [0.1, 0.1, 0.1]

[[lights]]
type = "point"
position = [2.0, 2.5, 4.0]
intensity = [0.9, 0.9, 0.9]

[materials.m]
color = [0.75, 0.25, 0.15]
ks = 0.0
shininess = 30.0

[[objects]]
shape = "sphere"
radius = 1.0
segments = 16
material = "m"
`;

let browser, demo, sphere, dir;

before(async () => {
  dir = scratch();
  writeScene(dir, 'sphere.toml', SPHERE);
  browser = await launch();
  demo = await startViewer(['--save-dir', dir]);
  sphere = await startViewer([join(dir, 'sphere.toml')]);
});

after(async () => {
  await browser?.close();
  for (const v of [demo, sphere]) if (v) assert.equal((await v.stop()).code, 0, 'chiaro view stops cleanly on Ctrl-C');
});

// Sets a panel control (data-knob = id): a slider or number to `value`, a select to it, a checkbox to it, a button clicked.
async function knob(page, id, value) {
  await page.evaluate(([id, value]) => {
    const box = document.querySelector(`[data-knob="${id}"]`);
    if (!box) throw new Error(`no control ${id}`);
    const input = box.matches('input, select, button') ? box : box.querySelector('input');
    if (input.tagName === 'BUTTON') return input.click();
    if (input.type === 'checkbox') {
      if (input.checked !== value) input.click();
      return;
    }
    input.value = value;
    input.dispatchEvent(new Event(input.tagName === 'SELECT' ? 'change' : 'input', { bubbles: true }));
  }, [id, value]);
  await waitStill(page);
}

const brightness = (img, i) => img.data[i] + img.data[i + 1] + img.data[i + 2];

async function shot(page, name) {
  await page.screenshot({ path: join(ARTEFACTS, name) });
}

test('the page shows what chiaro render makes of the same state', async () => {
  const page = await openPage(browser, demo.url, 640, 400);
  await shot(page, 'demo.png');
  const still = await stillPixels(page);
  assert.equal(still.width, 640);
  assert.equal(still.height, 400);
  const reference = await pngFilePixels(page, render(null, join(dir, 'demo-render.png'), ['--width', '640', '--height', '400', '--set', 'image.samples=4']));
  const d = difference(still, reference);
  assert.ok(d.mean < 0.5 && d.max <= 8, `still vs chiaro render: mean ${d.mean}, max ${d.max}`);
  const canvas = await canvasPixels(page);
  const c = difference(canvas, reference);
  assert.ok(c.mean < 1.5, `canvas vs chiaro render: mean ${c.mean}, max ${c.max}`);
  await page.close();
});

test('a drag orbits the camera', async () => {
  const page = await openPage(browser, demo.url, 640, 400);
  const before = await page.evaluate(() => window.chiaro.camera);
  const image0 = await stillPixels(page);
  const box = await page.locator('#overlay').boundingBox();
  const [x, y] = [box.x + box.width / 2, box.y + box.height / 2];
  await page.mouse.move(x, y);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) await page.mouse.move(x + 10 * k, y, { steps: 1 });
  await page.mouse.up();
  await waitStill(page);
  await shot(page, 'orbit.png');
  const after = await page.evaluate(() => window.chiaro.camera);
  const azimuth = (c) => Math.atan2(c.eye[0] - c.target[0], c.eye[2] - c.target[2]);
  const turned = azimuth(after) - azimuth(before);
  // Turntable: 100 px to the right turn the eye by −100 × 0.008 rad about the up axis.
  assert.ok(Math.abs(turned + 0.8) < 0.05, `azimuth turned by ${turned}`);
  const dist = (c) => Math.hypot(...c.eye.map((e, i) => e - c.target[i]));
  assert.ok(Math.abs(dist(after) - dist(before)) < 1e-3, 'the distance to the target stays');
  assert.ok(difference(image0, await stillPixels(page)).mean > 3, 'the image changed');
  const server = await page.evaluate(() => window.chiaro.frame);
  assert.equal(server.still, true);
  await page.close();
});

test('raising Ks brightens the highlight', async () => {
  const page = await openPage(browser, sphere.url, 320, 240);
  const dull = await stillPixels(page);
  await knob(page, 'material-m-ks', 0.9);
  await shot(page, 'ks.png');
  const shiny = await stillPixels(page);
  // The highlight region: the 1 % brightest pixels of the shiny image.
  const order = [...Array(shiny.width * shiny.height).keys()].sort((a, b) => brightness(shiny, 4 * b) - brightness(shiny, 4 * a));
  const top = order.slice(0, Math.floor(order.length / 100));
  const mean = (img) => top.reduce((s, p) => s + brightness(img, 4 * p), 0) / top.length;
  assert.ok(mean(shiny) > mean(dull) + 90, `highlight ${mean(dull)} → ${mean(shiny)}`);
  await page.close();
});

test("a light's own specular and diffuse intensities switch off its highlight and its diffuse light", async () => {
  const page = await openPage(browser, sphere.url, 320, 240);
  await knob(page, 'material-m-ks', 0.9);
  const shiny = await stillPixels(page);
  const order = [...Array(shiny.width * shiny.height).keys()].sort((a, b) => brightness(shiny, 4 * b) - brightness(shiny, 4 * a));
  const top = order.slice(0, Math.floor(order.length / 100));
  const mean = (img, pixels) => pixels.reduce((s, p) => s + brightness(img, 4 * p), 0) / pixels.length;
  // A lit pixel far from the highlight (left of the centre, level with it): diffuse only.
  const side = [120 * 320 + 110];
  await knob(page, 'light-1-specular', 0);
  await shot(page, 'light-specular-off.png');
  const matte = await stillPixels(page);
  assert.ok(mean(matte, top) < mean(shiny, top) - 90, `highlight ${mean(shiny, top)} → ${mean(matte, top)} without the light's specular`);
  assert.ok(Math.abs(mean(matte, side) - mean(shiny, side)) <= 6, `the diffuse side stays: ${mean(shiny, side)} → ${mean(matte, side)}`);
  const light = await page.evaluate(() => window.chiaro.state.lights[1]);
  assert.deepEqual(light.specular, [0, 0, 0]);
  await knob(page, 'light-1-diffuse', 0);
  const dark = await stillPixels(page);
  assert.ok(mean(dark, side) < mean(matte, side) - 60, `the lit side ${mean(matte, side)} → ${mean(dark, side)} without the light's diffuse`);
  await page.close();
});

test('flat shading shows the facets', async () => {
  const page = await openPage(browser, sphere.url, 320, 240);
  await knob(page, 'shading-all', 'phong');
  const smooth = await stillPixels(page);
  await knob(page, 'shading-all', 'flat');
  await shot(page, 'flat.png');
  const flat = await stillPixels(page);
  // Inside the sphere: how often a pixel equals its right neighbour exactly.
  const flatness = (img) => {
    let same = 0, n = 0;
    for (let y = 80; y < 160; y++) for (let x = 120; x < 200; x++) {
      const i = 4 * (y * img.width + x);
      n++;
      if (brightness(img, i) === brightness(img, i + 4)) same++;
    }
    return same / n;
  };
  assert.ok(flatness(flat) > 0.7 && flatness(smooth) < 0.5, `equal neighbours: flat ${flatness(flat)}, phong ${flatness(smooth)}`);
  await page.close();
});

test('a section plane shows its cap', async () => {
  const page = await openPage(browser, sphere.url, 320, 240);
  await knob(page, 'add-section-z', true);
  await shot(page, 'section.png');
  const capped = await stillPixels(page);
  const state = await page.evaluate(() => window.chiaro.state);
  assert.equal(state.sections.length, 1);
  await knob(page, 'section-0-cap', false);
  const open = await stillPixels(page);
  const region = (img) => {
    const values = [];
    for (let y = 100; y < 140; y++) for (let x = 140; x < 180; x++) values.push(brightness(img, 4 * (y * img.width + x)));
    const mean = values.reduce((a, b) => a + b) / values.length;
    return { mean, spread: Math.max(...values) - Math.min(...values) };
  };
  const cap = region(capped);
  // The cap is a flat disc facing the camera, lit by the light in front: one even colour.
  assert.ok(cap.spread < 25 && cap.mean > 60, `cap region ${JSON.stringify(cap)}`);
  // Without it the inside of the sphere shows, shaded across the region.
  assert.ok(region(open).spread > cap.spread + 20, `without the cap: ${JSON.stringify(region(open))}, with: ${JSON.stringify(cap)}`);
  await page.close();
});

test('a saved TOML renders to the same image', async () => {
  const page = await openPage(browser, demo.url, 480, 300);
  await knob(page, 'material-red_plastic-ks', 0.9);
  await knob(page, 'shading-all', 'gouraud');
  await knob(page, 'add-section-x', true);
  await knob(page, 'save-scene', true);
  await page.waitForFunction(() => document.getElementById('info').textContent.startsWith('saved'));
  const saved = join(dir, 'view.toml');
  assert.ok(existsSync(saved));
  await shot(page, 'saved.png');
  const still = await stillPixels(page);
  const rendered = await pngFilePixels(page, render(saved, join(dir, 'saved-render.png')));
  const d = difference(still, rendered);
  assert.ok(d.mean === 0 && d.max === 0, `saved scene vs still: mean ${d.mean}, max ${d.max}`);
  await page.close();
});

test('a click picks the object under the cursor', async () => {
  const page = await openPage(browser, sphere.url, 320, 240);
  const box = await page.locator('#overlay').boundingBox();
  await page.mouse.click(box.x + 160, box.y + 120);
  await page.waitForFunction(() => window.chiaro.picked);
  const hit = await page.evaluate(() => window.chiaro.picked);
  assert.equal(hit.object, 0);
  assert.equal(hit.label, '0: sphere');
  assert.equal(hit.material, 'm');
  assert.ok(hit.triangles > 100, `${hit.triangles} triangles`);
  assert.match(await page.locator('#info').textContent(), /sphere: material m, \d+ triangles/);
  await page.evaluate(() => { window.chiaro.picked.x = -1; });
  await page.mouse.click(box.x + 5, box.y + 5);
  await page.waitForFunction(() => window.chiaro.picked.x === 5);
  assert.equal(await page.evaluate(() => window.chiaro.picked.object), null);
  await page.close();
});

test('the wheel zooms towards the cursor', async () => {
  const page = await openPage(browser, sphere.url, 320, 240);
  const before = await page.evaluate(() => window.chiaro.camera);
  const box = await page.locator('#overlay').boundingBox();
  await page.mouse.move(box.x + 240, box.y + 120);
  await page.mouse.wheel(0, -200);
  await waitStill(page);
  const after = await page.evaluate(() => window.chiaro.camera);
  const dist = (c) => Math.hypot(...c.eye.map((e, i) => e - c.target[i]));
  assert.ok(dist(after) < 0.9 * dist(before), `closer: ${dist(before)} → ${dist(after)}`);
  assert.ok(after.target[0] > before.target[0] + 0.05, `towards the cursor on the right: target x ${after.target[0]}`);
  await page.close();
});

test("dragging a point light's handle moves the light", async () => {
  const page = await openPage(browser, sphere.url, 320, 240);
  // As the lights panel does: the page's list changed, then sent whole.
  await page.evaluate(() => {
    const state = window.chiaro.state;
    state.lights = [{ kind: 'ambient', intensity: [0.1, 0.1, 0.1] }, { kind: 'point', position: [1.2, 0.9, 1.5], intensity: [0.9, 0.9, 0.9] }];
    window.chiaro.send({ type: 'lights', lights: state.lights });
  });
  await waitStill(page);
  const lit = await stillPixels(page);
  const [handle] = await page.evaluate(() => window.chiaro.handles());
  assert.equal(handle.light, 1);
  const box = await page.locator('#overlay').boundingBox();
  await page.mouse.move(box.x + handle.x, box.y + handle.y);
  await page.mouse.down();
  for (let k = 1; k <= 8; k++) await page.mouse.move(box.x + handle.x - 20 * k, box.y + handle.y);
  await page.mouse.up();
  await waitStill(page);
  await shot(page, 'light-drag.png');
  const moved = await page.evaluate(() => window.chiaro.state.lights[1].position);
  assert.ok(moved[0] < 0, `the light moved left: ${moved}`);
  assert.ok(Math.abs(moved[2] - 1.5) < 0.3 && Math.abs(moved[1] - 0.9) < 0.05, `in the plane facing the camera: ${moved}`);
  // The panel's sliders follow the handle (the sphere is at the origin;
  // the scene's light showed atan2(2, 4) = 27°).
  const azimuth = await page.evaluate(() => +document.querySelector('[data-knob="light-1-azimuth"] input').value);
  const expected = (Math.atan2(moved[0], moved[2]) * 180) / Math.PI;
  assert.ok(Math.abs(azimuth - expected) <= 1, `the azimuth slider shows ${azimuth}°, the light is at ${expected.toFixed(1)}°`);
  const camera = await page.evaluate(() => window.chiaro.camera);
  assert.deepEqual(camera.eye, [0, 0, 4], 'the camera did not orbit');
  assert.ok(difference(lit, await stillPixels(page)).mean > 2, 'the lighting changed');
  await page.close();
});

test('the trackball turns the up vector with the view, the turntable keeps it', async () => {
  const page = await openPage(browser, sphere.url, 320, 240);
  const box = await page.locator('#overlay').boundingBox();
  const dragDown = async () => {
    const [x, y] = [box.x + 160, box.y + 60];
    await page.mouse.move(x, y);
    await page.mouse.down();
    for (let k = 1; k <= 10; k++) await page.mouse.move(x, y + 10 * k);
    await page.mouse.up();
    await waitStill(page);
    return page.evaluate(() => window.chiaro.camera);
  };
  const angle = (a, b) => Math.acos(Math.min(1, a.reduce((s, x, i) => s + x * b[i], 0) / (Math.hypot(...a) * Math.hypot(...b))));
  const start = await page.evaluate(() => window.chiaro.camera);
  const turntable = await dragDown();
  assert.deepEqual(turntable.up, start.up, 'the turntable keeps the scene up');
  assert.ok(turntable.eye[1] > start.eye[1] + 1, `a drag down lifts the eye: ${turntable.eye}`);
  await knob(page, 'orbit', 'trackball');
  const trackball = await dragDown();
  // The image's true up before: u = r × f with r = f × up.
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const f = turntable.target.map((t, i) => t - turntable.eye[i]);
  const trueUp = cross(cross(f, turntable.up), f);
  // 100 px at 0.008 rad per px: the view, its up included, turns by 0.8 rad.
  assert.ok(Math.abs(angle(trackball.up, trueUp) - 0.8) < 0.05, `up turned by ${angle(trackball.up, trueUp)}`);
  assert.ok(angle(trackball.up, start.up) > 1, 'no longer the scene up');
  await page.close();
});

test('a finger drags to orbit and two fingers pinch to zoom', async () => {
  const page = await openPage(browser, sphere.url, 320, 240);
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 2 });
  const box = await page.locator('#overlay').boundingBox();
  const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x: box.x + x, y: box.y + y, id })) });
  const azimuth = (c) => Math.atan2(c.eye[0] - c.target[0], c.eye[2] - c.target[2]);
  const dist = (c) => Math.hypot(...c.eye.map((e, i) => e - c.target[i]));
  const start = await page.evaluate(() => window.chiaro.camera);
  // One finger, 100 px to the right: the turntable turns the eye by −0.8 rad, as the mouse does.
  await touch('touchStart', [[160, 120]]);
  for (let k = 1; k <= 10; k++) await touch('touchMove', [[160 + 10 * k, 120]]);
  await touch('touchEnd', []);
  await waitStill(page);
  const orbited = await page.evaluate(() => window.chiaro.camera);
  assert.ok(Math.abs(azimuth(orbited) - azimuth(start) + 0.8) < 0.05, `a finger turned the azimuth by ${azimuth(orbited) - azimuth(start)}`);
  assert.ok(Math.abs(dist(orbited) - dist(start)) < 1e-3, 'the distance to the target stays');
  // Two fingers moving apart about the centre: closer, the target kept (no pan).
  await touch('touchStart', [[140, 120], [180, 120]]);
  for (let k = 1; k <= 8; k++) await touch('touchMove', [[140 - 8 * k, 120], [180 + 8 * k, 120]]);
  await touch('touchEnd', []);
  await waitStill(page);
  await shot(page, 'pinch.png');
  const pinched = await page.evaluate(() => window.chiaro.camera);
  assert.ok(dist(pinched) < 0.8 * dist(orbited), `spread fingers zoom in: ${dist(orbited)} → ${dist(pinched)}`);
  assert.ok(Math.abs(azimuth(pinched) - azimuth(orbited)) < 0.02, 'a pinch does not orbit');
  await page.close();
});

test('the keyboard orbits, zooms and fits', async () => {
  const page = await openPage(browser, sphere.url, 320, 240);
  const azimuth = (c) => Math.atan2(c.eye[0] - c.target[0], c.eye[2] - c.target[2]);
  const dist = (c) => Math.hypot(...c.eye.map((e, i) => e - c.target[i]));
  const start = await page.evaluate(() => window.chiaro.camera);
  await page.locator('#overlay').focus();
  await page.keyboard.press('ArrowRight');
  await page.keyboard.press('ArrowRight');
  await waitStill(page);
  const turned = await page.evaluate(() => window.chiaro.camera);
  assert.ok(azimuth(turned) - azimuth(start) < -0.05, `ArrowRight orbits like a drag to the right: ${azimuth(turned) - azimuth(start)}`);
  await page.keyboard.press('+');
  await waitStill(page);
  const zoomed = await page.evaluate(() => window.chiaro.camera);
  assert.ok(dist(zoomed) < 0.95 * dist(turned), `'+' zooms in: ${dist(turned)} → ${dist(zoomed)}`);
  await page.keyboard.press('f');
  await waitStill(page);
  const fitted = await page.evaluate(() => window.chiaro.camera);
  assert.ok(dist(fitted) > dist(zoomed), `'f' fits all, farther than the zoom: ${dist(zoomed)} → ${dist(fitted)}`);
  await page.close();
});
