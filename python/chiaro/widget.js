// chiaro.Viewer's page side (an anywidget module): shows the PNG frames the
// kernel renders, turns drags, the wheel and the sliders into messages, and
// asks for the full still once the pointer rests.

const REST_MS = 150;

const STYLE = `
.chiaro-viewer { display: flex; gap: 12px; align-items: flex-start; font: 12px sans-serif; }
.chiaro-frame { cursor: grab; touch-action: none; max-width: 100%; user-select: none; }
.chiaro-panel { display: flex; flex-direction: column; gap: 2px; min-width: 240px; }
.chiaro-row { display: grid; grid-template-columns: 8em 1fr 3.5em; align-items: center; gap: 4px; }
.chiaro-title { font-weight: bold; margin-top: 6px; }
`;

function slider(label, value, min, max, step, send) {
  const row = document.createElement('label');
  row.className = 'chiaro-row';
  const input = Object.assign(document.createElement('input'), { type: 'range', min, max, step, value });
  const shown = Object.assign(document.createElement('span'), { textContent: (+value).toFixed(2) });
  input.addEventListener('input', () => { shown.textContent = (+input.value).toFixed(2); send(+input.value); });
  row.append(label, input, shown);
  return row;
}

function render({ model, el }) {
  const img = Object.assign(document.createElement('img'), { draggable: false, className: 'chiaro-frame' });
  const panel = Object.assign(document.createElement('div'), { className: 'chiaro-panel' });
  let rest = null;
  const send = (message) => {
    model.send(message);
    clearTimeout(rest);
    rest = setTimeout(() => model.send({ type: 'rest' }), REST_MS);
  };
  const show = () => {
    const url = URL.createObjectURL(new Blob([model.get('frame')], { type: 'image/png' }));
    img.onload = () => URL.revokeObjectURL(url);
    img.src = url;
    img.dataset.still = model.get('still');
  };
  const controls = () => {
    const c = model.get('controls');
    if (c.size) Object.assign(img.style, { width: `${c.size[0]}px`, height: `${c.size[1]}px` });
    panel.replaceChildren();
    const shading = document.createElement('select');
    for (const s of ['flat', 'gouraud', 'phong']) shading.append(new Option(s, s, false, s === c.shading));
    shading.addEventListener('change', () => send({ type: 'shading', value: shading.value }));
    const shadingRow = Object.assign(document.createElement('label'), { className: 'chiaro-row' });
    shadingRow.append('shading', shading);
    panel.append(shadingRow);
    for (const [name, m] of Object.entries(c.materials || {})) {
      panel.append(Object.assign(document.createElement('div'), { className: 'chiaro-title', textContent: name }));
      for (const [key, label, max, step] of [['ka', 'Ka', 1, 0.01], ['kd', 'Kd', 1, 0.01], ['ks', 'Ks', 1, 0.01], ['shininess', 'n', 256, 1]]) {
        panel.append(slider(label, m[key], key === 'shininess' ? 1 : 0, max, step, (v) => send({ type: 'material', name, key, value: v })));
      }
    }
    (c.lights || []).forEach((l, index) => {
      panel.append(slider(`light ${index} (${l.type})`, l.intensity, 0, 2, 0.01, (v) => send({ type: 'light', index, value: v })));
    });
  };
  let drag = null;
  img.addEventListener('pointerdown', (e) => { drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey }; img.setPointerCapture(e.pointerId); });
  img.addEventListener('pointermove', (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    Object.assign(drag, { x: e.clientX, y: e.clientY });
    if (dx || dy) send({ type: drag.pan ? 'pan' : 'orbit', dx, dy });
  });
  img.addEventListener('pointerup', () => { drag = null; });
  img.addEventListener('wheel', (e) => { e.preventDefault(); send({ type: 'zoom', steps: -Math.sign(e.deltaY) }); }, { passive: false });
  model.on('change:frame', show);
  model.on('change:controls', controls);
  const box = Object.assign(document.createElement('div'), { className: 'chiaro-viewer' });
  box.append(Object.assign(document.createElement('style'), { textContent: STYLE }), img, panel);
  el.append(box);
  show();
  controls();
}

export default { render };
