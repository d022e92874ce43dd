// The side panels, built from the server's `state` message: view, lights,
// materials, objects, CAD aids, sections, compare, save. Each control sends
// the change it makes (docs/viewer.md); lists (lights, sections) are sent whole.

const el = (tag, props = {}, ...children) => {
  const e = Object.assign(document.createElement(tag), props);
  for (const c of children) e.append(c);
  return e;
};
const hex = (c) => '#' + c.map((x) => Math.round(Math.min(1, Math.max(0, x)) * 255).toString(16).padStart(2, '0')).join('');
const unhex = (h) => [1, 3, 5].map((i) => parseInt(h.slice(i, i + 2), 16) / 255);
const round = (x) => Math.round(x * 1000) / 1000;

// A labelled control; `id` names it for tests (data-knob).
function row(label, control, id) {
  if (id) control.dataset.knob = id;
  return el('label', { className: 'row' }, el('span', { textContent: label }), control);
}
function slider(value, min, max, step, onInput) {
  const input = el('input', { type: 'range', min, max, step, value });
  const out = el('output', { textContent: round(value) });
  input.addEventListener('input', () => {
    out.textContent = round(+input.value);
    onInput(+input.value);
  });
  const box = el('span', { className: 'slider' }, input, out);
  box.input = input;
  return box;
}
function check(value, onChange) {
  const input = el('input', { type: 'checkbox', checked: value });
  input.addEventListener('change', () => onChange(input.checked));
  return input;
}
function select(options, value, onChange) {
  const s = el('select', {}, ...options.map((o) => el('option', { value: o, textContent: o, selected: o === value })));
  s.addEventListener('change', () => onChange(s.value));
  return s;
}
function color(value, onInput) {
  const input = el('input', { type: 'color', value: hex(value) });
  input.addEventListener('input', () => onInput(unhex(input.value)));
  return input;
}
function button(text, onClick, id) {
  const b = el('button', { textContent: text, type: 'button' });
  b.addEventListener('click', onClick);
  if (id) b.dataset.knob = id;
  return b;
}
function numbers(values, step, onChange) {
  const inputs = values.map((v) => el('input', { type: 'number', step, value: round(v), className: 'num' }));
  inputs.forEach((i) => i.addEventListener('change', () => onChange(inputs.map((x) => +x.value))));
  return el('span', {}, ...inputs);
}

// Azimuth and elevation (degrees, Y up) of a vector, and back.
export const toAngles = (v) => ({ az: (Math.atan2(v[0], v[2]) * 180) / Math.PI, el: (Math.asin(v[1] / (Math.hypot(...v) || 1)) * 180) / Math.PI, d: Math.hypot(...v) });
export const fromAngles = (az, elev, d) => {
  const a = (az * Math.PI) / 180, e = (elev * Math.PI) / 180;
  return [d * Math.cos(e) * Math.sin(a), d * Math.sin(e), d * Math.cos(e) * Math.cos(a)];
};

export class Panels {
  constructor(root, app) {
    this.root = root;
    this.app = app;
  }

  show(state) {
    this.state = state;
    const b = state.bounds ?? { min: [-1, -1, -1], max: [1, 1, 1] };
    this.center = b.min.map((x, i) => (x + b.max[i]) / 2);
    this.size = Math.hypot(...b.max.map((x, i) => x - b.min[i])) || 1;
    this.root.replaceChildren(
      this.section('View', this.viewPanel()),
      this.section('Lights', this.lightsPanel()),
      this.section('Materials', this.materialsPanel()),
      this.section('Objects', this.objectsPanel()),
      this.section('CAD aids', this.cadPanel()),
      this.section('Sections', this.sectionsPanel()),
      this.section('Compare', this.comparePanel()),
      this.section('Save', this.savePanel()),
    );
  }

  // The lights panel built again from the page's state (a handle was dragged).
  refreshLights() {
    const old = this.root.querySelector('#panel-lights');
    if (!old) return;
    const fresh = this.section('Lights', this.lightsPanel());
    fresh.open = old.open;
    old.replaceWith(fresh);
  }

  section(title, ...content) {
    return el('details', { open: true, className: 'panel', id: 'panel-' + title.toLowerCase().replace(/ /g, '-') }, el('summary', { textContent: title }), ...content);
  }

  // Sends a change, and keeps it in the page's copy of the state, so panels built again show it.
  send(message) {
    const { type, name, index, ...change } = message;
    const target = {
      render: this.state.render,
      shadows: this.state.shadows,
      material: this.state.materials.find((m) => m.name === name),
      object: this.state.objects[index],
    }[type];
    if (target) Object.assign(target, change);
    this.app.send(message);
  }

  viewPanel() {
    const cam = this.app.camera();
    const views = ['front', 'back', 'top', 'bottom', 'left', 'right', 'iso'];
    return el('div', {},
      el('div', { className: 'buttons' }, button('fit', () => this.app.fit(), 'fit'), ...views.map((v) => button(v, () => this.app.fit(v), 'view-' + v))),
      row('orbit', select(['turntable', 'trackball'], this.app.orbitMode, (m) => (this.app.orbitMode = m)), 'orbit'),
      row('projection', select(['perspective', 'orthographic'], cam.projection, (p) => {
        // Orthographic frames what perspective showed at the target: h = 2 d tan(fov / 2).
        const c = this.app.camera(), d = Math.hypot(...c.eye.map((e, k) => e - c.target[k]));
        this.app.setCamera({ ...c, projection: p, view_height: p === 'orthographic' ? 2 * d * Math.tan((c.fov * Math.PI) / 360) : c.view_height });
      }), 'projection'),
      row('fov', slider(cam.fov, 5, 120, 1, (f) => this.app.setCamera({ ...this.app.camera(), fov: f })), 'fov'),
    );
  }

  lightsPanel() {
    const lights = this.state.lights;
    const sendLights = () => this.send({ type: 'lights', lights });
    const list = lights.map((l, i) => {
      const scalar = Math.max(...l.intensity, 1e-6), tint = l.intensity.map((x) => x / scalar);
      const setIntensity = (c, s) => { l.intensity = c.map((x) => x * s); sendLights(); };
      let tintNow = tint, scalarNow = scalar;
      const box = el('div', { className: 'item' },
        el('div', { className: 'title' }, `${i}: ${l.kind}`, button('remove', () => { lights.splice(i, 1); sendLights(); this.show(this.state); }, `light-${i}-remove`)),
        row('colour', color(tint, (c) => { tintNow = c; setIntensity(tintNow, scalarNow); }), `light-${i}-color`),
        row('intensity', slider(scalar, 0, 2, 0.01, (s) => { scalarNow = s; setIntensity(tintNow, scalarNow); }), `light-${i}-intensity`));
      if (l.kind === 'point' || l.kind === 'directional') {
        const rel = l.kind === 'point' ? l.position.map((x, k) => x - this.center[k]) : l.direction.map((x) => -x);
        const a = toAngles(rel);
        const place = () => {
          if (l.kind === 'point') l.position = fromAngles(a.az, a.el, a.d).map((x, k) => x + this.center[k]);
          else l.direction = fromAngles(a.az, a.el, 1).map((x) => -x);
          sendLights();
          this.app.redrawHandles();
        };
        // The light's own diffuse and specular intensities (scene keys
        // `diffuse`, `specular`; IL when unset), in the light's colour.
        for (const term of ['diffuse', 'specular']) {
          const own = Math.max(...(l[term] ?? l.intensity));
          box.append(row(term, slider(own, 0, 2, 0.01, (s) => { l[term] = tintNow.map((x) => x * s); sendLights(); }), `light-${i}-${term}`));
        }
        box.append(
          row('azimuth', slider(a.az, -180, 180, 1, (v) => { a.az = v; place(); }), `light-${i}-azimuth`),
          row('elevation', slider(a.el, -89, 89, 1, (v) => { a.el = v; place(); }), `light-${i}-elevation`));
        if (l.kind === 'point') box.append(row('distance', slider(a.d, 0.05 * this.size, 5 * this.size, 0.01 * this.size, (v) => { a.d = v; place(); }), `light-${i}-distance`));
        box.append(row('shadows', check(l.shadows, (on) => { l.shadows = on; sendLights(); }), `light-${i}-shadows`));
        const soft = l.kind === 'point' ? 'radius' : 'angle';
        box.append(row(soft, slider(l[soft] ?? 0, 0, l.kind === 'point' ? 0.2 * this.size : 10, l.kind === 'point' ? 0.002 * this.size : 0.1, (v) => { l[soft] = v; sendLights(); }), `light-${i}-${soft}`));
      }
      return box;
    });
    const addLight = (kind) => {
      const d = this.size;
      const light = { kind, intensity: kind === 'ambient' ? [0.1, 0.1, 0.1] : [0.6, 0.6, 0.6] };
      if (kind === 'point') Object.assign(light, { position: fromAngles(30, 40, d).map((x, k) => x + this.center[k]), shadows: false, radius: 0 });
      if (kind === 'directional') Object.assign(light, { direction: fromAngles(-30, 50, 1).map((x) => -x), shadows: false, angle: 0 });
      lights.push(light);
      sendLights();
      this.show(this.state);
    };
    const sh = this.state.shadows;
    return el('div', {}, ...list,
      el('div', { className: 'buttons' }, ...['ambient', 'point', 'directional'].map((k) => button('+ ' + k, () => addLight(k), 'add-' + k))),
      row('shadow method', select(['map', 'ray'], sh.method, (m) => this.send({ type: 'shadows', method: m })), 'shadow-method'),
      row('map softness', slider(sh.softness, 0, 4, 0.1, (v) => this.send({ type: 'shadows', softness: v })), 'shadow-softness'));
  }

  materialsPanel() {
    const r = this.state.render;
    const terms = [...r.terms];
    const names = ['ambient', 'diffuse', 'specular'];
    const termRow = el('div', { className: 'buttons' }, ...names.map((n, k) => row(n, check(terms[k], (on) => { terms[k] = on; this.send({ type: 'render', terms }); }), 'term-' + n)));
    const list = this.state.materials.map((m) => {
      const send = (change) => this.send({ type: 'material', name: m.name, ...change });
      const knob = (key) => `material-${m.name}-${key}`;
      const box = el('div', { className: 'item' }, el('div', { className: 'title', textContent: m.name }),
        row('colour C', color(m.color, (c) => send({ color: c })), knob('color')),
        row('Ka', slider(m.ka, 0, 1, 0.01, (v) => send({ ka: v })), knob('ka')),
        row('Kd', slider(m.kd, 0, 1, 0.01, (v) => send({ kd: v })), knob('kd')),
        row('Ks', slider(m.ks, 0, 1, 0.01, (v) => send({ ks: v })), knob('ks')),
        row('n', slider(m.shininess, 1, 256, 1, (v) => send({ shininess: v })), knob('shininess')),
        row('specular weight', select(['constant', 'fresnel'], m.specular_weight, (v) => send({ specular_weight: v })), knob('weight')),
        row('opacity', slider(m.opacity, 0, 1, 0.01, (v) => send({ opacity: v })), knob('opacity')));
      if (m.texture !== null) box.append(row('texture', check(m.texture, (on) => send({ texture: on })), knob('texture')));
      return box;
    });
    return el('div', {}, el('div', { className: 'hint', textContent: 'terms of eq. 7' }), termRow, ...list);
  }

  objectsPanel() {
    const shadings = ['flat', 'gouraud', 'phong'];
    const all = row('shading (all)', select(shadings, this.state.render.shading, (s) => this.send({ type: 'render', shading: s })), 'shading-all');
    const list = this.state.objects.map((o) => {
      const send = (change) => this.send({ type: 'object', index: o.index, ...change });
      const knob = (key) => `object-${o.index}-${key}`;
      return el('div', { className: 'item' },
        el('div', { className: 'title', textContent: `${o.label} (${o.triangles} triangles)` }),
        row('visible', check(o.visible, (v) => send({ visible: v })), knob('visible')),
        row('shading', select(['default', ...shadings], o.shading ?? 'default', (s) => send({ shading: s })), knob('shading')),
        row('move', numbers(o.position, 0.1, (p) => send({ position: p })), knob('position')),
        row('rotate °', numbers(o.rotation, 5, (p) => send({ rotation: p })), knob('rotation')),
        row('scale', numbers(o.scale, 0.1, (p) => send({ scale: p })), knob('scale')),
        row('casts shadows', check(o.casts_shadows, (v) => send({ casts_shadows: v })), knob('casts')),
        row('receives shadows', check(o.receives_shadows, (v) => send({ receives_shadows: v })), knob('receives')));
    });
    return el('div', {}, all, ...list);
  }

  cadPanel() {
    const r = this.state.render;
    const edges = new Set(r.edges);
    const kinds = ['feature', 'silhouette', 'boundary', 'all'];
    return el('div', {},
      row('style', select(['shaded', 'wireframe', 'hidden-line'], r.style, (s) => this.send({ type: 'render', style: s })), 'style'),
      el('div', { className: 'buttons' }, ...kinds.map((k) => row(k, check(edges.has(k), (on) => {
        on ? edges.add(k) : edges.delete(k);
        this.send({ type: 'render', edges: [...edges] });
      }), 'edges-' + k))),
      row('hidden edges', select(['none', 'dashed', 'faint'], r.hidden, (h) => this.send({ type: 'render', hidden: h })), 'hidden'),
      row('x-ray', check(r.xray, (on) => this.send({ type: 'render', xray: on })), 'xray'),
      row('transparency', select(['sorted', 'screen-door'], r.transparency, (t) => this.send({ type: 'render', transparency: t })), 'transparency'));
  }

  sectionsPanel() {
    const sections = this.state.sections;
    const sendSections = () => this.send({ type: 'sections', sections });
    const list = sections.map((s, i) => {
      const knob = (key) => `section-${i}-${key}`;
      // Offset of the plane from the scene's centre along its normal.
      const offset = s.point.reduce((acc, x, k) => acc + (x - this.center[k]) * s.normal[k], 0);
      const move = (v) => { s.point = this.center.map((c, k) => c + s.normal[k] * v); sendSections(); };
      return el('div', { className: 'item' },
        el('div', { className: 'title' }, `plane ${i}, normal ${s.normal.map(round).join(', ')}`,
          button('flip', () => { s.normal = s.normal.map((x) => -x); sendSections(); this.show(this.state); }, knob('flip')),
          button('remove', () => { sections.splice(i, 1); sendSections(); this.show(this.state); }, knob('remove'))),
        row('offset', slider(offset, -this.size / 2, this.size / 2, this.size / 200, move), knob('offset')),
        row('cap', check(s.cap, (on) => { s.cap = on; sendSections(); }), knob('cap')),
        row('hatch', check(s.hatch, (on) => { s.hatch = on; sendSections(); }), knob('hatch')));
    });
    const add = (normal) => {
      sections.push({ point: [...this.center], normal, cap: true, hatch: false });
      sendSections();
      this.show(this.state);
    };
    return el('div', {}, ...list, el('div', { className: 'buttons' },
      button('+ x', () => add([1, 0, 0]), 'add-section-x'), button('+ y', () => add([0, 1, 0]), 'add-section-y'), button('+ z', () => add([0, 0, 1]), 'add-section-z')));
  }

  comparePanel() {
    const presets = {
      'Gouraud | Phong': [{ type: 'render', shading: 'gouraud' }, { type: 'render', shading: 'phong' }],
      'flat | Phong': [{ type: 'render', shading: 'flat' }, { type: 'render', shading: 'phong' }],
      'map | ray shadows': [{ type: 'shadows', method: 'map' }, { type: 'shadows', method: 'ray' }],
      'sorted | screen-door': [{ type: 'render', transparency: 'sorted' }, { type: 'render', transparency: 'screen-door' }],
    };
    for (const m of this.state.materials) {
      presets[`${m.name}: n 10 | 100`] = [{ type: 'material', name: m.name, shininess: 10 }, { type: 'material', name: m.name, shininess: 100 }];
    }
    let chosen = Object.keys(presets)[0];
    const apply = (on) => {
      const [left, right] = presets[chosen];
      if (on) this.send(left);
      this.send({ type: 'compare', on, right: on ? [right] : [] });
    };
    const toggle = check(false, apply);
    return el('div', {},
      row('split view', toggle, 'compare'),
      row('left | right', select(Object.keys(presets), chosen, (c) => { chosen = c; if (toggle.checked) apply(true); }), 'compare-preset'));
  }

  savePanel() {
    const line = this.state.render.style !== 'shaded';
    const image = el('input', { type: 'text', value: line ? 'view.svg' : 'view.png' });
    const scene = el('input', { type: 'text', value: 'view.toml' });
    return el('div', {},
      row('image', image, 'save-image-name'), button('save image', () => this.send({ type: 'save', what: 'image', name: image.value }), 'save-image'),
      row('scene', scene, 'save-scene-name'), button('save scene', () => this.send({ type: 'save', what: 'scene', name: scene.value }), 'save-scene'),
      el('div', { className: 'hint', textContent: `saved beside the scene (or in --save-dir)` }));
  }
}
