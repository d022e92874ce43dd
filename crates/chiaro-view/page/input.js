// Mouse, touch and keyboard turned into camera moves: orbit (turntable
// about the scene's up, or trackball), pan, zoom to the cursor; the camera
// maths (the same look-at and projection as chiaro's camera) for placing
// and dragging light handles.

export const ORBIT_RAD_PER_PX = 0.008;
const ZOOM_PER_WHEEL_UNIT = 0.0015;
const KEY_ORBIT_RAD = 0.087; // 5 degrees
const KEY_ZOOM = 0.85;
const CLICK_MAX_PX = 4;

export const add = (a, b) => a.map((x, i) => x + b[i]);
export const sub = (a, b) => a.map((x, i) => x - b[i]);
export const scale = (a, s) => a.map((x) => x * s);
export const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
export const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
export const length = (a) => Math.hypot(...a);
export const normalize = (a) => scale(a, 1 / (length(a) || 1));

// v turned by `angle` about unit `axis` (Rodrigues).
export function rotate(v, axis, angle) {
  const c = Math.cos(angle), s = Math.sin(angle);
  return add(add(scale(v, c), scale(cross(axis, v), s)), scale(axis, dot(axis, v) * (1 - c)));
}

// The camera's frame: forward, right and true up (unit), distance to the target.
export function frame(cam) {
  const f = normalize(sub(cam.target, cam.eye));
  const r = normalize(cross(f, cam.up));
  return { f, r, u: cross(r, f), d: length(sub(cam.target, cam.eye)) };
}

// Half the view's height at the target's distance, in world units.
function halfHeight(cam) {
  const { d } = frame(cam);
  return cam.projection === 'orthographic' ? cam.view_height / 2 : d * Math.tan((cam.fov * Math.PI) / 360);
}

// Orbit the eye about the target: turntable about `axis` (the scene's up), pitch clamped.
export function orbitTurntable(cam, axis, dx, dy) {
  const a = normalize(axis);
  let offset = rotate(sub(cam.eye, cam.target), a, -dx * ORBIT_RAD_PER_PX);
  const { r } = frame({ ...cam, eye: add(cam.target, offset) });
  const pitched = rotate(offset, r, -dy * ORBIT_RAD_PER_PX);
  const sine = length(cross(normalize(pitched), a));
  if (sine > 0.02) offset = pitched;
  return { ...cam, eye: add(cam.target, offset), up: a };
}

// Orbit as a trackball: the drag's direction on screen picks the axis; up turns too.
export function orbitTrackball(cam, dx, dy) {
  const { r, u } = frame(cam);
  const axisRaw = add(scale(u, -dx), scale(r, -dy));
  if (length(axisRaw) === 0) return cam;
  const axis = normalize(axisRaw), angle = Math.hypot(dx, dy) * ORBIT_RAD_PER_PX;
  return { ...cam, eye: add(cam.target, rotate(sub(cam.eye, cam.target), axis, angle)), up: rotate(u, axis, angle) };
}

// Move eye and target so the scene follows the cursor by (dx, dy) pixels of a canvas `h` high.
export function pan(cam, dx, dy, h) {
  const { r, u } = frame(cam);
  const perPx = (2 * halfHeight(cam)) / h;
  const move = add(scale(r, -dx * perPx), scale(u, dy * perPx));
  return { ...cam, eye: add(cam.eye, move), target: add(cam.target, move) };
}

// Scale the view by `s` (< 1 closer) about the point under (x, y) of a w × h canvas.
export function zoomAt(cam, s, x, y, w, h) {
  const { r, u, f } = frame(cam);
  const hh = halfHeight(cam), ndcX = (2 * x) / w - 1, ndcY = 1 - (2 * y) / h;
  const offset = add(scale(r, ndcX * hh * (w / h)), scale(u, ndcY * hh));
  const p = add(cam.target, offset); // on the plane through the target facing the eye
  const about = (q) => add(p, scale(sub(q, p), s));
  if (cam.projection === 'orthographic') {
    const target = about(cam.target);
    return { ...cam, target, eye: add(target, scale(f, -frame(cam).d)), view_height: cam.view_height * s };
  }
  return { ...cam, eye: about(cam.eye), target: about(cam.target) };
}

// Canvas pixel of world point p (null behind the eye), and its depth along forward.
export function project(cam, p, w, h) {
  const { r, u, f } = frame(cam);
  const q = sub(p, cam.eye), z = dot(q, f);
  if (z <= 0 && cam.projection !== 'orthographic') return null;
  const hh = cam.projection === 'orthographic' ? cam.view_height / 2 : z * Math.tan((cam.fov * Math.PI) / 360);
  const x = dot(q, r) / (hh * (w / h)), y = dot(q, u) / hh;
  return { x: ((x + 1) / 2) * w, y: ((1 - y) / 2) * h, depth: z };
}

// The world point at canvas pixel (x, y) and `depth` along forward.
export function unproject(cam, x, y, depth, w, h) {
  const { r, u, f } = frame(cam);
  const hh = cam.projection === 'orthographic' ? cam.view_height / 2 : depth * Math.tan((cam.fov * Math.PI) / 360);
  const ndcX = (2 * x) / w - 1, ndcY = 1 - (2 * y) / h;
  return add(add(cam.eye, scale(f, depth)), add(scale(r, ndcX * hh * (w / h)), scale(u, ndcY * hh)));
}

// Wires `canvas` to `view`: { camera(), setCamera(cam), axis(), mode(), pick(x, y),
// handleAt(x, y), dragHandle(i, x, y), fit() }; coordinates in canvas pixels.
export function attach(canvas, view) {
  const pointers = new Map();
  let drag = null;
  const pos = (e) => {
    const b = canvas.getBoundingClientRect();
    return { x: ((e.clientX - b.left) * canvas.width) / b.width, y: ((e.clientY - b.top) * canvas.height) / b.height };
  };
  canvas.addEventListener('pointerdown', (e) => {
    canvas.setPointerCapture(e.pointerId);
    const p = pos(e);
    pointers.set(e.pointerId, p);
    const handle = pointers.size === 1 ? view.handleAt(p.x, p.y) : -1;
    drag = { start: p, last: p, moved: 0, button: e.button, shift: e.shiftKey, handle };
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!pointers.has(e.pointerId) || !drag) return;
    const p = pos(e), before = pointers.get(e.pointerId);
    pointers.set(e.pointerId, p);
    if (pointers.size === 2) return pinch(e.pointerId, before, p);
    const dx = p.x - drag.last.x, dy = p.y - drag.last.y;
    drag.last = p;
    drag.moved += Math.abs(dx) + Math.abs(dy);
    if (drag.handle >= 0) return view.dragHandle(drag.handle, p.x, p.y);
    const cam = view.camera();
    if (drag.button === 2 || drag.button === 1 || drag.shift) view.setCamera(pan(cam, dx, dy, canvas.height));
    else if (view.mode() === 'trackball') view.setCamera(orbitTrackball(cam, dx, dy));
    else view.setCamera(orbitTurntable(cam, view.axis(), dx, dy));
  });
  const end = (e) => {
    pointers.delete(e.pointerId);
    if (drag && pointers.size === 0) {
      if (drag.moved < CLICK_MAX_PX && drag.button === 0) view.pick(drag.start.x, drag.start.y);
      drag = null;
    }
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  // Two fingers: the change of their distance zooms, their midpoint pans.
  function pinch(id, before, after) {
    const other = [...pointers.entries()].find(([k]) => k !== id)[1];
    const d0 = Math.hypot(before.x - other.x, before.y - other.y), d1 = Math.hypot(after.x - other.x, after.y - other.y);
    const mx = (after.x + other.x) / 2, my = (after.y + other.y) / 2;
    let cam = pan(view.camera(), (after.x - before.x) / 2, (after.y - before.y) / 2, canvas.height);
    if (d1 > 0 && d0 > 0) cam = zoomAt(cam, d0 / d1, mx, my, canvas.width, canvas.height);
    drag.moved += CLICK_MAX_PX;
    view.setCamera(cam);
  }
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    const p = pos(e);
    view.setCamera(zoomAt(view.camera(), Math.exp(e.deltaY * ZOOM_PER_WHEEL_UNIT), p.x, p.y, canvas.width, canvas.height));
  }, { passive: false });
  canvas.tabIndex = 0;
  canvas.addEventListener('keydown', (e) => {
    const cam = view.camera(), step = KEY_ORBIT_RAD / ORBIT_RAD_PER_PX, w = canvas.width, h = canvas.height;
    const moves = {
      ArrowLeft: () => (e.shiftKey ? pan(cam, 20, 0, h) : orbitTurntable(cam, view.axis(), -step, 0)),
      ArrowRight: () => (e.shiftKey ? pan(cam, -20, 0, h) : orbitTurntable(cam, view.axis(), step, 0)),
      ArrowUp: () => (e.shiftKey ? pan(cam, 0, 20, h) : orbitTurntable(cam, view.axis(), 0, -step)),
      ArrowDown: () => (e.shiftKey ? pan(cam, 0, -20, h) : orbitTurntable(cam, view.axis(), 0, step)),
      '+': () => zoomAt(cam, KEY_ZOOM, w / 2, h / 2, w, h),
      '=': () => zoomAt(cam, KEY_ZOOM, w / 2, h / 2, w, h),
      '-': () => zoomAt(cam, 1 / KEY_ZOOM, w / 2, h / 2, w, h),
    };
    if (e.key === 'f') return view.fit();
    if (moves[e.key]) {
      e.preventDefault();
      view.setCamera(moves[e.key]());
    }
  });
}
