// The labelling page (paper figure 2c). Served from the tactile binary; talks only to the
// server that served it. See crates/label/src/app.rs for the API.
'use strict';
(() => {
  const $ = (id) => document.getElementById(id);
  const canvas = $('gl');

  // Exposed for the browser test and for debugging from the console.
  const state = {
    session: null, mesh: -1, geo: null, labels: [], sel: [], busy: false, ready: false,
    lastSaved: null, lastUndone: null, hint: true, cam: null, error: null,
  };
  window.tactileLabel = state;

  // ---------------------------------------------------------------- server
  async function api(path, body) {
    const opts = body === undefined ? {} : {
      method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
    };
    const r = await fetch(path, opts);
    let j = null;
    try { j = await r.json(); } catch (e) { j = { error: 'HTTP ' + r.status }; }
    if (!r.ok) throw new Error(j.error || ('HTTP ' + r.status));
    return j;
  }

  async function geometry(i) {
    const r = await fetch('/api/mesh/' + i + '/geometry');
    if (!r.ok) throw new Error('cannot load mesh ' + i + ': HTTP ' + r.status);
    const buf = await r.arrayBuffer();
    const head = new Uint32Array(buf, 0, 4);
    const magic = String.fromCharCode(...new Uint8Array(buf, 0, 4));
    if (magic !== 'TMSH' || head[1] !== 1) throw new Error('unknown mesh payload');
    const n = head[2], f = head[3];
    let at = 16;
    const pos = new Float32Array(buf, at, 3 * n); at += 12 * n;
    const nrm = new Float32Array(buf, at, 3 * n); at += 12 * n;
    const faces = new Uint32Array(buf, at, 3 * f); at += 12 * f;
    const region = new Uint8Array(buf, at, n);
    return { n, f, pos, nrm, faces, region };
  }

  // ---------------------------------------------------------------- vectors
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const norm = (a) => { const l = Math.hypot(a[0], a[1], a[2]) || 1; return [a[0] / l, a[1] / l, a[2] / l]; };
  const vtx = (g, i) => [g.pos[3 * i], g.pos[3 * i + 1], g.pos[3 * i + 2]];
  // Rotates v about the unit axis k by angle t (Rodrigues).
  function rotate(v, k, t) {
    const c = Math.cos(t), s = Math.sin(t);
    return add(add(mul(v, c), mul(cross(k, v), s)), mul(k, dot(k, v) * (1 - c)));
  }

  // ---------------------------------------------------------------- camera
  // Orthographic, like raster::Camera: screen x = w/2 + (p-t).right * s, y = h/2 - (p-t).up * s,
  // s = h / (2 half), right = up x eye. The first view frames the bounding sphere as
  // Camera::fit_sphere with a 5% margin, looking at the mesh's front (eye direction = front) with
  // its up axis on top.
  function resetCamera() {
    const m = state.session.meshes[state.mesh];
    const w = canvas.clientWidth, h = canvas.clientHeight;
    const aspect = w / h;
    const eye = norm(m.front), right = norm(cross(m.up, eye)), up = norm(cross(eye, right));
    state.cam = {
      target: m.center.slice(), eye, up, right,
      half: Math.max(m.radius / 0.9 / Math.min(aspect, 1), 1e-6), radius: m.radius,
    };
    draw();
  }

  function project(p) {
    const c = state.cam, w = canvas.clientWidth, h = canvas.clientHeight;
    const d = sub(p, c.target), s = h / (2 * c.half);
    return [w / 2 + dot(d, c.right) * s, h / 2 - dot(d, c.up) * s, -dot(d, c.eye)];
  }

  function orbit(dx, dy) {
    const c = state.cam, k = 0.008;
    const r1 = (v) => rotate(v, c.up, -dx * k);
    c.eye = norm(r1(c.eye)); c.right = norm(r1(c.right));
    const r2 = (v) => rotate(v, c.right, -dy * k);
    c.eye = norm(r2(c.eye)); c.up = norm(r2(c.up));
    c.right = norm(cross(c.up, c.eye));
    c.up = norm(cross(c.eye, c.right));
  }

  function pan(dx, dy) {
    const c = state.cam, mpp = 2 * c.half / canvas.clientHeight;
    c.target = add(c.target, add(mul(c.right, -dx * mpp), mul(c.up, dy * mpp)));
  }

  // ---------------------------------------------------------------- picking
  // The click's ray against every triangle (both windings); the nearest corner of the front-most
  // hit is the picked vertex.
  function pick(x, y) {
    const g = state.geo, c = state.cam, h = canvas.clientHeight, w = canvas.clientWidth;
    const mpp = 2 * c.half / h;
    const far = 4 * (c.radius + Math.hypot(...sub(c.target, state.session.meshes[state.mesh].center)));
    const o = add(add(add(c.target, mul(c.right, (x - w / 2) * mpp)), mul(c.up, (h / 2 - y) * mpp)), mul(c.eye, far));
    const d = mul(c.eye, -1);
    const P = g.pos, F = g.faces;
    let best = Infinity, bestFace = -1;
    for (let f = 0; f < g.f; f++) {
      const i0 = 3 * F[3 * f], i1 = 3 * F[3 * f + 1], i2 = 3 * F[3 * f + 2];
      const e1x = P[i1] - P[i0], e1y = P[i1 + 1] - P[i0 + 1], e1z = P[i1 + 2] - P[i0 + 2];
      const e2x = P[i2] - P[i0], e2y = P[i2 + 1] - P[i0 + 1], e2z = P[i2 + 2] - P[i0 + 2];
      const px = d[1] * e2z - d[2] * e2y, py = d[2] * e2x - d[0] * e2z, pz = d[0] * e2y - d[1] * e2x;
      const det = e1x * px + e1y * py + e1z * pz;
      if (Math.abs(det) < 1e-20) continue;
      const inv = 1 / det;
      const tx = o[0] - P[i0], ty = o[1] - P[i0 + 1], tz = o[2] - P[i0 + 2];
      const u = (tx * px + ty * py + tz * pz) * inv;
      if (u < -1e-7 || u > 1 + 1e-7) continue;
      const qx = ty * e1z - tz * e1y, qy = tz * e1x - tx * e1z, qz = tx * e1y - ty * e1x;
      const v = (d[0] * qx + d[1] * qy + d[2] * qz) * inv;
      if (v < -1e-7 || u + v > 1 + 1e-7) continue;
      const t = (e2x * qx + e2y * qy + e2z * qz) * inv;
      if (t > 0 && t < best) { best = t; bestFace = f; }
    }
    if (bestFace < 0) return -1;
    const hit = add(o, mul(d, best));
    let vBest = -1, dBest = Infinity;
    for (let k = 0; k < 3; k++) {
      const vi = F[3 * bestFace + k];
      const dd = dot(sub(vtx(g, vi), hit), sub(vtx(g, vi), hit));
      if (dd < dBest) { dBest = dd; vBest = vi; }
    }
    return vBest;
  }

  // ---------------------------------------------------------------- WebGL
  const gl = canvas.getContext('webgl2', { antialias: true, preserveDrawingBuffer: true });
  let prog = null, buffers = null;
  const VS = `#version 300 es
  in vec3 pos; in vec3 nrm; in vec3 col;
  uniform mat4 vp; uniform vec3 eye; uniform vec3 key; uniform float pointSize; uniform float zBias;
  out vec3 vcol; out float shade;
  void main() {
    gl_Position = vp * vec4(pos, 1.0);
    gl_Position.z -= zBias;
    gl_PointSize = pointSize;
    // A key light from the upper left (fixed to the camera) and a head light; two-sided.
    vec3 n = normalize(nrm);
    if (dot(n, eye) < 0.0) n = -n;
    shade = 0.22 + 0.5 * max(dot(n, key), 0.0) + 0.33 * max(dot(n, eye), 0.0);
    vcol = col;
  }`;
  const FS = `#version 300 es
  precision mediump float;
  in vec3 vcol; in float shade;
  uniform vec4 solid;
  out vec4 outColor;
  void main() {
    if (solid.a > 0.0) {
      vec2 q = gl_PointCoord - 0.5;
      if (dot(q, q) > 0.25) discard;
      outColor = vec4(solid.rgb, 1.0);
    } else {
      outColor = vec4(vcol * shade, 1.0);
    }
  }`;

  function compile(type, src) {
    const s = gl.createShader(type);
    gl.shaderSource(s, src); gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
    return s;
  }

  function setupGl() {
    prog = gl.createProgram();
    gl.attachShader(prog, compile(gl.VERTEX_SHADER, VS));
    gl.attachShader(prog, compile(gl.FRAGMENT_SHADER, FS));
    gl.linkProgram(prog);
    if (!gl.getProgramParameter(prog, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(prog));
  }

  function upload(g) {
    const mk = (target, data) => { const b = gl.createBuffer(); gl.bindBuffer(target, b); gl.bufferData(target, data, gl.STATIC_DRAW); return b; };
    if (buffers) for (const k of ['pos', 'nrm', 'col', 'idx', 'pts']) gl.deleteBuffer(buffers[k]);
    buffers = {
      pos: mk(gl.ARRAY_BUFFER, g.pos), nrm: mk(gl.ARRAY_BUFFER, g.nrm),
      col: mk(gl.ARRAY_BUFFER, new Float32Array(3 * g.n)), idx: mk(gl.ELEMENT_ARRAY_BUFFER, g.faces),
      pts: gl.createBuffer(), npts: 0,
    };
    colors();
  }

  // Base grey; the hint's area tinted.
  function colors() {
    const g = state.geo, col = new Float32Array(3 * g.n), area = state.hint ? hintArea() : -1;
    for (let i = 0; i < g.n; i++) {
      const hot = g.region[i] === area;
      col[3 * i] = hot ? 0.98 : 0.80; col[3 * i + 1] = hot ? 0.80 : 0.80; col[3 * i + 2] = hot ? 0.45 : 0.82;
    }
    gl.bindBuffer(gl.ARRAY_BUFFER, buffers.col);
    gl.bufferData(gl.ARRAY_BUFFER, col, gl.STATIC_DRAW);
  }

  function pointsUpload(list) {
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffers.pts);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint32Array(list), gl.DYNAMIC_DRAW);
    buffers.npts = list.length;
  }

  function viewProj() {
    const c = state.cam, w = canvas.clientWidth, h = canvas.clientHeight;
    const zr = 2 * (c.radius + Math.hypot(...sub(c.target, state.session.meshes[state.mesh].center)));
    const rows = [mul(c.right, 1 / (c.half * w / h)), mul(c.up, 1 / c.half), mul(c.eye, -1 / zr)];
    const m = new Float32Array(16);
    for (let r = 0; r < 3; r++) {
      for (let k = 0; k < 3; k++) m[4 * k + r] = rows[r][k];
      m[12 + r] = -dot(rows[r], c.target);
    }
    m[15] = 1;
    return m;
  }

  let pending = false;
  function draw() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => { pending = false; render(); });
  }

  function render() {
    if (!state.geo || !gl) return;
    const dpr = window.devicePixelRatio || 1;
    const w = Math.round(canvas.clientWidth * dpr), h = Math.round(canvas.clientHeight * dpr);
    if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
    gl.viewport(0, 0, w, h);
    gl.clearColor(1, 1, 1, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.useProgram(prog);
    const attr = (name, buf) => {
      const loc = gl.getAttribLocation(prog, name);
      gl.bindBuffer(gl.ARRAY_BUFFER, buf);
      gl.enableVertexAttribArray(loc);
      gl.vertexAttribPointer(loc, 3, gl.FLOAT, false, 0, 0);
    };
    attr('pos', buffers.pos); attr('nrm', buffers.nrm); attr('col', buffers.col);
    gl.uniformMatrix4fv(gl.getUniformLocation(prog, 'vp'), false, viewProj());
    const c = state.cam;
    gl.uniform3fv(gl.getUniformLocation(prog, 'eye'), c.eye);
    gl.uniform3fv(gl.getUniformLocation(prog, 'key'), norm(add(add(mul(c.eye, 0.8), mul(c.up, 0.5)), mul(c.right, -0.35))));
    const solid = gl.getUniformLocation(prog, 'solid');
    const size = gl.getUniformLocation(prog, 'pointSize');
    const bias = gl.getUniformLocation(prog, 'zBias');
    gl.uniform4f(solid, 0, 0, 0, 0); gl.uniform1f(size, 1); gl.uniform1f(bias, 0);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffers.idx);
    gl.drawElements(gl.TRIANGLES, 3 * state.geo.f, gl.UNSIGNED_INT, 0);
    // Vertices already labelled, as small dark dots; then the current picks.
    gl.uniform1f(bias, 0.004);
    if (buffers.npts > 0) {
      gl.uniform4f(solid, 0.15, 0.15, 0.15, 1); gl.uniform1f(size, 6 * dpr);
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, buffers.pts);
      gl.drawElements(gl.POINTS, buffers.npts, gl.UNSIGNED_INT, 0);
    }
    markers();
  }

  function markers() {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    ['markerA', 'markerB'].forEach((id, k) => {
      const el = $(id), v = state.sel[k];
      if (v === undefined) { el.hidden = true; return; }
      const q = project(vtx(state.geo, v));
      el.hidden = q[0] < 0 || q[1] < 0 || q[0] > w || q[1] > h;
      el.style.left = q[0] + 'px'; el.style.top = q[1] + 'px';
    });
  }

  // ---------------------------------------------------------------- coverage hint
  function regionCounts() {
    const k = state.session.coverage_regions, counts = new Array(k).fill(0);
    for (const l of state.labels) { counts[state.geo.region[l.a]]++; counts[state.geo.region[l.b]]++; }
    return counts.slice(0, Math.max(...state.geo.region) + 1);
  }
  function hintArea() {
    if (!state.labels.length) return -1;
    const c = regionCounts();
    let best = 0;
    for (let i = 1; i < c.length; i++) if (c[i] < c[best]) best = i;
    return best;
  }
  function showHint() {
    const c = regionCounts(), covered = c.filter((x) => x > 0).length;
    let text;
    if (!state.labels.length) text = 'Pick points all over the shape, not only in one place.';
    else if (covered === c.length) text = `Good spread: all ${c.length} areas of this shape have picks. Keep choosing points all over it.`;
    else text = `Your picks touch ${covered} of ${c.length} areas of this shape. Spread them over the whole shape: try the ` +
      (state.hint ? 'highlighted (yellow) area next.' : 'parts you have not picked yet (H highlights one).');
    $('hint').textContent = text;
  }

  // ---------------------------------------------------------------- page text
  function status(text, kind) {
    const s = $('status');
    s.textContent = text; s.className = kind || '';
  }

  function showCounter() {
    const s = state.session, m = s.meshes[state.mesh];
    const goal = s.goal_per_mesh;
    let text = `Shape ${state.mesh + 1} of ${s.meshes.length} · ${m.labels} label${m.labels === 1 ? '' : 's'} here (goal ${goal}) · ${s.total} in all`;
    if (m.labels >= goal) text += state.mesh + 1 < s.meshes.length ? ' · goal reached: press N for the next shape' : ' · goal reached';
    $('counter').textContent = text;
    $('prev').disabled = state.mesh === 0;
    $('next').disabled = state.mesh + 1 >= s.meshes.length;
  }

  function showPicks() {
    const [a, b] = state.sel;
    $('picks').textContent = a === undefined ? 'No points picked.' :
      b === undefined ? `A = vertex ${a}. Now click a second point for B.` :
      `A = vertex ${a}, B = vertex ${b}. Press A, B or S.`;
  }

  function refresh() {
    pointsUpload([...new Set(state.labels.flatMap((l) => [l.a, l.b]))]);
    colors(); showCounter(); showHint(); showPicks(); draw();
  }

  // ---------------------------------------------------------------- actions
  async function openMesh(i) {
    state.ready = false;
    state.mesh = i;
    state.sel = [];
    const m = state.session.meshes[i];
    $('meshname').textContent = `· ${m.name}`;
    $('size').textContent = m.size_text || '';
    status(`Loading ${m.name}…`, 'busy');
    const [g, l] = await Promise.all([geometry(i), api('/api/mesh/' + i + '/labels')]);
    state.geo = g;
    state.labels = l.labels;
    upload(g);
    resetCamera();
    refresh();
    status(`${m.name}: ${g.n} vertices. Click a point to start.`);
    requestAnimationFrame(() => { state.ready = true; });
  }

  async function label(answer) {
    if (state.busy) return;
    if (state.sel.length < 2) { status('Pick two points first: click A, then B.', 'error'); return; }
    state.busy = true;
    const [a, b] = state.sel;
    status('Saving…', 'busy');
    try {
      const r = await api('/api/label', { mesh: state.mesh, a, b, answer });
      state.labels.push({ a: r.a, b: r.b, relation: r.relation, line: r.line });
      state.session.meshes[state.mesh].labels = r.mesh_labels;
      state.session.total = r.total;
      state.sel = [];
      state.lastSaved = r;
      const said = answer === 'S' ? 'A and B the same' : `${answer} more`;
      status(`Saved (${said}) as line ${r.line} of ${state.session.file}.`);
      refresh();
    } catch (e) {
      status('Not saved: ' + e.message, 'error');
    } finally {
      state.busy = false;
    }
  }

  async function undo() {
    if (state.busy) return;
    state.busy = true;
    status('Undoing…', 'busy');
    try {
      const r = await api('/api/undo', {});
      state.session.meshes[r.mesh].labels = r.mesh_labels;
      state.session.total = r.total;
      state.lastUndone = r;
      if (r.mesh === state.mesh) {
        state.labels = state.labels.filter((l) => l.line !== r.line);
        state.sel = [r.a, r.b];
      }
      const where = r.mesh === state.mesh ? '' : ` on shape ${r.mesh + 1}`;
      status(`Undone: line ${r.line}${where} (vertices ${r.a} and ${r.b}) is gone from the file.`);
      refresh();
    } catch (e) {
      status('Nothing undone: ' + e.message, 'error');
    } finally {
      state.busy = false;
    }
  }

  function go(delta) {
    const i = state.mesh + delta;
    if (state.busy || i < 0 || i >= state.session.meshes.length) return;
    openMesh(i).catch((e) => status(e.message, 'error'));
  }

  // ---------------------------------------------------------------- input
  let drag = null;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    canvas.focus();
    drag = { x: e.clientX, y: e.clientY, x0: e.clientX, y0: e.clientY, panning: e.button === 2 || e.shiftKey, moved: false };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag || !state.cam) return;
    const dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    if (Math.hypot(e.clientX - drag.x0, e.clientY - drag.y0) > 4) drag.moved = true;
    if (!drag.moved) return;
    drag.x = e.clientX; drag.y = e.clientY;
    if (drag.panning) pan(dx, dy); else orbit(dx, dy);
    draw();
  });
  canvas.addEventListener('pointerup', (e) => {
    const d = drag;
    drag = null;
    if (!d || d.moved || e.button !== 0 || !state.geo) return;
    const r = canvas.getBoundingClientRect();
    const v = pick(e.clientX - r.left, e.clientY - r.top);
    if (v < 0) { status('That click missed the shape.', 'error'); return; }
    if (state.sel.length >= 2) state.sel = [];
    if (state.sel[0] === v) { status('That is point A again: pick a different point for B.', 'error'); return; }
    state.sel.push(v);
    status(state.sel.length === 1 ? 'A picked. Now click a second point for B.' : 'Now press A, B or S.');
    showPicks(); draw();
  });
  canvas.addEventListener('wheel', (e) => {
    if (!state.cam) return;
    e.preventDefault();
    state.cam.half *= Math.exp(e.deltaY * 0.0015);
    draw();
  }, { passive: false });
  window.addEventListener('resize', () => draw());
  $('prev').addEventListener('click', () => go(-1));
  $('next').addEventListener('click', () => go(1));
  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey || !state.session) return;
    const k = e.key.toLowerCase();
    if (k === 'a' || k === 'b' || k === 's') label(k.toUpperCase());
    else if (k === 'u') undo();
    else if (k === 'n') go(1);
    else if (k === 'p') go(-1);
    else if (k === 'h') { state.hint = !state.hint; refresh(); }
    else if (k === 'r') resetCamera();
    else if (k === 'escape') { state.sel = []; showPicks(); draw(); status('Picks cleared.'); }
    else return;
    e.preventDefault();
  });

  // ---------------------------------------------------------------- start
  async function main() {
    if (!gl) { $('nogl').hidden = false; throw new Error('WebGL 2 is not available'); }
    setupGl();
    const s = await api('/api/session');
    state.session = s;
    $('modality').textContent = `Label ${s.modality}`;
    $('question').textContent = s.question;
    $('rule').textContent = s.answer_rule;
    for (const n of s.notes) { const p = document.createElement('p'); p.textContent = n; $('notes').appendChild(p); }
    let first = s.meshes.findIndex((m) => m.labels < s.goal_per_mesh);
    await openMesh(first < 0 ? 0 : first);
  }
  main().catch((e) => { state.error = e.message; status(e.message, 'error'); });
})();
