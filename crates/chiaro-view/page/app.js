// The page: a canvas showing the server's frames, the panels beside it,
// a status line; input moves the camera and light handles, changes go to
// the server as messages. Scripts read window.chiaro (stats, state, camera, frames).

import { Connection } from './protocol.js';
import { attach, project, unproject } from './input.js';
import { Panels } from './panels.js';

const canvas = document.getElementById('view');
const overlay = document.getElementById('overlay');
const handleLayer = document.getElementById('handles');
const status = document.getElementById('status');
const info = document.getElementById('info');
const context = canvas.getContext('2d');
const HANDLE_PX = 7; // the handle's radius in CSS pixels (style.css)

const app = {
  state: null,
  cam: null,
  orbitMode: 'turntable',
  axis: [0, 1, 0],
  frame: null,
  stills: 0,
  stillBlob: null,
  picked: null,
  messages: [],
  camera: () => app.cam,
  setCamera(cam) {
    app.cam = cam;
    app.send({ type: 'camera', ...cam });
    app.redrawHandles();
  },
  fit(view) {
    app.send(view ? { type: 'fit', view } : { type: 'fit' });
  },
  send: (m) => connection.send(m),
  // Point lights whose handle is drawn and may be dragged.
  handles() {
    if (!app.state || !app.cam) return [];
    return app.state.lights.map((l, i) => ({ l, i })).filter(({ l }) => l.kind === 'point')
      .map(({ l, i }) => ({ i, p: project(app.cam, l.position, canvas.width, canvas.height) })).filter((h) => h.p);
  },
  // Handles are small elements moved over the canvas (no canvas repaint per move).
  redrawHandles() {
    const shown = app.handles();
    while (handleLayer.children.length < shown.length) handleLayer.append(Object.assign(document.createElement('div'), { className: 'handle' }));
    [...handleLayer.children].forEach((el, k) => {
      el.hidden = k >= shown.length;
      if (!el.hidden) el.style.transform = `translate(${shown[k].p.x / devicePixelRatio}px, ${shown[k].p.y / devicePixelRatio}px)`;
    });
  },
};

function resize() {
  const box = canvas.parentElement.getBoundingClientRect();
  const w = Math.max(16, Math.round(box.width * devicePixelRatio)), h = Math.max(16, Math.round(box.height * devicePixelRatio));
  if (w === canvas.width && h === canvas.height) return;
  canvas.width = overlay.width = w;
  canvas.height = overlay.height = h;
  app.send({ type: 'viewport', width: w, height: h });
  app.redrawHandles();
}

const panels = new Panels(document.getElementById('panels'), app);
let frameTimes = [];

const connection = new Connection(`ws://${location.host}${location.pathname}ws`, {
  open() {
    canvas.width = canvas.height = 0;
    resize();
  },
  close() {
    status.textContent = 'disconnected: restart chiaro view and reload the page';
  },
  state(message) {
    app.state = message;
    app.cam = message.camera;
    app.axis = message.camera.up;
    panels.show(message);
    app.redrawHandles();
  },
  camera(message) {
    app.cam = message.camera;
    app.axis = message.camera.up;
    panels.show(app.state);
    app.redrawHandles();
  },
  error(message) {
    app.messages.push(message.message);
    info.textContent = 'error: ' + message.message;
  },
  pick(message) {
    app.picked = message;
    info.textContent = message.object === null ? 'nothing there' : `${message.label}: material ${message.material ?? '(its own / default)'}, ${message.triangles} triangles`;
  },
  saved(message) {
    info.textContent = `saved ${message.name} (${message.bytes} bytes)`;
  },
  reloaded(message) {
    info.textContent = `reloaded ${message.origin}`;
  },
  async frame(header, bitmap, blob) {
    context.imageSmoothingEnabled = true;
    context.drawImage(bitmap, 0, 0, canvas.width, canvas.height);
    app.frame = header;
    dispatchEvent(new CustomEvent('chiaro-frame', { detail: header }));
    if (header.still) {
      app.stills += 1;
      app.stillBlob = blob;
    }
    const now = performance.now();
    frameTimes = frameTimes.filter((t) => now - t < 1000);
    frameTimes.push(now);
    const s = connection.stats;
    status.textContent = `${header.still ? 'still' : 'moving'} ${header.width}×${header.height}, ${header.samples} sample${header.samples > 1 ? 's' : ''}, ` +
      `frame ${header.render_ms.toFixed(1)} ms, latency ${s.last_latency_ms.toFixed(0)} ms (median ${s.median_latency_ms.toFixed(0)}), ${frameTimes.length} fps`;
  },
});

attach(overlay, {
  camera: () => app.cam,
  setCamera: (cam) => app.setCamera(cam),
  axis: () => app.axis,
  mode: () => app.orbitMode,
  fit: () => app.fit(),
  pick: (x, y) => app.send({ type: 'pick', x: Math.floor(x), y: Math.floor(y) }),
  handleAt(x, y) {
    const near = app.handles().find((h) => Math.hypot(h.p.x - x, h.p.y - y) <= 2 * HANDLE_PX * devicePixelRatio);
    return near ? near.i : -1;
  },
  // A point light follows the cursor in the plane facing the camera.
  dragHandle(i, x, y) {
    const light = app.state.lights[i];
    const depth = project(app.cam, light.position, canvas.width, canvas.height).depth;
    light.position = unproject(app.cam, x, y, depth, canvas.width, canvas.height);
    app.send({ type: 'lights', lights: app.state.lights });
    app.redrawHandles();
    panels.refreshLights();
  },
});

new ResizeObserver(resize).observe(canvas.parentElement);

// What tests and benchmarks read (and the status line shows).
window.chiaro = {
  get stats() { return connection.stats; },
  get lastSent() { return connection.seq; },
  get state() { return app.state; },
  get camera() { return app.cam; },
  get frame() { return app.frame; },
  get stills() { return app.stills; },
  get picked() { return app.picked; },
  handles: () => app.handles().map((h) => ({ light: h.i, x: h.p.x, y: h.p.y })),
  get errors() { return app.messages; },
  send: (m) => app.send(m),
  setCamera: (cam) => app.setCamera(cam),
  async stillPng() {
    const bytes = new Uint8Array(await app.stillBlob.arrayBuffer());
    let text = '';
    for (let k = 0; k < bytes.length; k += 0x8000) text += String.fromCharCode(...bytes.subarray(k, k + 0x8000));
    return btoa(text);
  },
};
