// The page of `fieldray view` (docs/design.md §11). The server traces (POST /api/render with
// a merge patch of view keys) and returns float property channels; this page maps them into
// colour on the GPU (WebGL2, the shader below mirrors src/color/color_map.cpp), so colour
// controls never reach the server. Camera drags and sliders render at a reduced size and refine
// when the hand stops; any other change the server renders shows its preview first, then the
// full frame (progressive refinement); at most one request is in flight, a newer one waits (or
// replaces a refine).
'use strict';
(function () {
  const C = window.FieldrayColour, D = window.FieldrayDensityEditor;
  const $ = (id) => document.getElementById(id);
  const canvas = $('image'), legendCanvas = $('legend'), statusLine = $('status');

  // ---- state -------------------------------------------------------------------------------
  const params = new URLSearchParams(location.search);
  // The session's secret, from the address the server printed: every /api/ request carries it
  // in a header, which a cross-origin page cannot add without a preflight the server refuses.
  const token = params.get('token') || '';
  const api = (path, options = {}) => fetch(path, { ...options, headers: { 'X-Fieldray-Token': token } });
  let info = null;     // GET /api/info
  let camera = null;   // fitted world: eye, target, up, projection, fov | height
  let color = null;    // the scene's colour block, every key spelled out
  // An automatic look is asked for by name until a full frame's choice replaces it (a preview's
  // colours the preview meanwhile: the look is chosen from the full frame's pixels).
  let lookPending = false;
  let frame = null;    // the last frame drawn: header, channel arrays
  let density = null;  // the data editor (density_editor.js): field.range or field.transfer
  const view = { width: 0, height: 0, mode: 'emitter', tau: 1, gamma: 1, step: 0.5,
                 threshold: null, sliceAxis: 'z', sliceAt: 0.5, clip: 'scene', clipAt: 0.5,
                 lights: null };
  const stats = { renderRequests: 0, frames: 0, fullFrames: 0, roundTrips: [], remaps: [], errors: 0 };
  /// A preview keeps at least 160 pixels on its long side: coarser ones blown up to the
  /// canvas show blocks, not the field.
  const minPreviewScale = () => Math.min(1, Math.max(0.125, 160 / Math.max(view.width, view.height, 1)));
  let previewScale = 0.5, refineTimer = 0, refineDue = 0, inflight = null, queued = null;

  // ---- the scene patch: view keys only ----------------------------------------------------
  function cameraPatch() {
    const c = { view: null, frame: null, box: null, projection: camera.projection, eye: camera.eye, target: camera.target, up: camera.up };
    if (camera.projection === 'perspective') c.fov = camera.fov; else c.height = camera.height;
    return c;
  }
  function viewPatch(scale) {
    const p = { color: lookPending ? { look: 'auto' } : color };
    if (info.kind !== 'scene') return p;
    p.camera = cameraPatch();
    p.image = { width: Math.max(8, Math.round(view.width * scale)), height: Math.max(8, Math.round(view.height * scale)) };
    p.model = { tau: view.tau, gamma: view.gamma, step: view.step };
    p.mode = view.mode;
    const field = density && density.fieldPatch();
    if (field) p.field = field;
    if (view.mode === 'threshold') p.threshold = { value: view.threshold, window: null };
    if (view.mode === 'slice') {
      // an object merges over the scene's slices block (keeping its colour and range); a
      // list of planes is replaced
      p.slices = { planes: [{ axis: view.sliceAxis, at: view.sliceAt }] };
    }
    if (view.clip === 'none') p.clip = [];
    else if (view.clip !== 'scene') {
      const a = 'xyz'.indexOf(view.clip), [lo, hi] = info.extent.data;
      const point = [0, 1, 2].map((k) => 0.5 * (lo[k] + hi[k]));
      point[a] = lo[a] + view.clipAt * (hi[a] - lo[a]);
      const normal = [0, 0, 0];
      normal[a] = 1;
      p.clip = [{ point, normal, space: 'data' }];
    }
    if (view.lights !== null) {
      if (view.lights) {
        const base = info.scene.lights;
        const toward = sub(camera.eye, camera.target);
        p.lights = Array.isArray(base) && base.length ? base : [{ direction: normalize(toward) }];
        p.model.phase = (info.scene.model || {}).phase === 'paper' ? 'paper' : 'shaded';
      } else {
        p.lights = [];
        p.model.phase = 'none';
      }
    }
    return p;
  }

  // ---- vectors (fitted world) --------------------------------------------------------------
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const scale3 = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const length = (a) => Math.sqrt(dot(a, a));
  const normalize = (a) => scale3(a, 1 / (length(a) || 1));
  function rotate(v, axis, angle) {  // Rodrigues
    const k = normalize(axis), c = Math.cos(angle), s = Math.sin(angle);
    return add(add(scale3(v, c), scale3(cross(k, v), s)), scale3(k, dot(k, v) * (1 - c)));
  }

  // ---- camera gestures ---------------------------------------------------------------------
  function orbit(dx, dy) {
    const offset = sub(camera.eye, camera.target);
    const up = normalize(camera.up);
    const right = normalize(cross(offset, up));
    let o = rotate(offset, up, -dx * 0.01);
    const tilted = rotate(o, right, -dy * 0.01);
    if (Math.abs(dot(normalize(tilted), up)) < 0.995) o = tilted;  // never over the pole
    camera.eye = add(camera.target, o);
  }
  function pan(dx, dy) {
    const offset = sub(camera.eye, camera.target);
    const up = normalize(camera.up), right = normalize(cross(up, offset));
    const trueUp = normalize(cross(offset, right));
    const worldPerPixel = (camera.projection === 'perspective'
      ? 2 * length(offset) * Math.tan((camera.fov * Math.PI) / 360) : camera.height) / canvas.clientHeight;
    const move = add(scale3(right, -dx * worldPerPixel), scale3(trueUp, dy * worldPerPixel));
    camera.eye = add(camera.eye, move);
    camera.target = add(camera.target, move);
  }
  function zoom(factor) {
    if (camera.projection === 'perspective') camera.eye = add(camera.target, scale3(sub(camera.eye, camera.target), factor));
    else camera.height *= factor;
  }
  function gesture() { requestFrame(false); scheduleRefine(); }

  const pointers = new Map();
  let pinch = 0;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    if (info.kind !== 'scene') return;
    canvas.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 });
  });
  canvas.addEventListener('pointermove', (e) => {
    const p = pointers.get(e.pointerId);
    if (!p) return;
    const dx = e.clientX - p.x, dy = e.clientY - p.y;
    p.x = e.clientX, p.y = e.clientY;
    if (pointers.size === 2) {  // two fingers: pinch zooms, the midpoint pans
      const [a, b] = [...pointers.values()];
      const d = Math.hypot(a.x - b.x, a.y - b.y);
      if (pinch > 0) zoom(pinch / d);
      pinch = d;
      pan(dx / 2, dy / 2);
    } else if (p.pan) pan(dx, dy);
    else orbit(dx, dy);
    gesture();
  });
  const release = (e) => { pointers.delete(e.pointerId); if (pointers.size < 2) pinch = 0; };
  canvas.addEventListener('pointerup', release);
  canvas.addEventListener('pointercancel', release);
  canvas.addEventListener('wheel', (e) => {
    if (info.kind !== 'scene') return;
    e.preventDefault();
    zoom(Math.exp(e.deltaY * 0.001));
    gesture();
  }, { passive: false });
  $('reset').addEventListener('click', () => { camera = structuredClone(info.camera); refresh(); });

  // ---- requests ----------------------------------------------------------------------------
  /// A change the server renders: the preview first, shown at once at the canvas's size, then
  /// the full frame (progressive refinement: a 512² frame takes 0.25–0.55 s on 2 cores, its
  /// preview about a quarter of that).
  function refresh() {
    if (previewScale < 1 && info.kind === 'scene') requestFrame(false);
    requestFrame(true);
  }
  function scheduleRefine() {
    refineDue = performance.now() + 200;
    clearTimeout(refineTimer);
    refineTimer = setTimeout(() => requestFrame(true), 150);
  }
  /// Asks for the current view: full size, or the preview size while the hand moves.
  function requestFrame(full) {
    const want = { patch: viewPatch(full ? 1 : previewScale), full, asked: performance.now() };
    if (inflight) {
      if (inflight.full && !full) inflight.controller.abort();  // a refine the hand overtook
      else { queued = want; return; }
    }
    send(want);
  }
  async function send(want) {
    const controller = new AbortController();
    const mine = { controller, full: want.full };
    inflight = mine;
    stats.renderRequests++;
    const sent = performance.now();
    try {
      const response = await api('/api/render', { method: 'POST', body: JSON.stringify({ patch: want.patch }), signal: controller.signal });
      if (response.status === 409) return;  // superseded on the server by our own newer request
      if (!response.ok) throw new Error((await response.json()).error);
      const buffer = await response.arrayBuffer();
      const received = performance.now();
      const decoded = decodeFrame(buffer);
      const unpacked = performance.now();
      if (inflight === mine) {
        showFrame(decoded);
        const roundTrip = performance.now() - sent;
        stats.roundTrips.push({ ms: roundTrip, full: want.full, width: decoded.width, height: decoded.height,
                                serverMs: Number(response.headers.get('X-Render-Ms')), receivedMs: received - sent,
                                decodeMs: unpacked - received, showMs: performance.now() - unpacked,
                                colourMs: stats.remaps[stats.remaps.length - 1] });
        if (!want.full) previewScale = Math.min(1, Math.max(minPreviewScale(), previewScale * (roundTrip > 80 ? 0.8 : roundTrip < 40 ? 1.15 : 1)));
        status(`${decoded.width}×${decoded.height} in ${roundTrip.toFixed(0)} ms` + (decoded.header.warnings || []).map((w) => ' · ' + w).join(''));
      }
    } catch (e) {
      if (e.name !== 'AbortError') { stats.errors++; status(e.message, true); }
    } finally {
      if (inflight === mine) inflight = null;
    }
    if (!inflight && queued) { const next = queued; queued = null; send(next); }
  }
  function decodeFrame(buffer) {
    const bytes = new Uint8Array(buffer);
    if (String.fromCharCode(...bytes.subarray(0, 4)) !== 'FRF1') throw new Error('not a frame');
    const headerLength = new DataView(buffer).getUint32(4, true);
    const header = JSON.parse(new TextDecoder().decode(bytes.subarray(8, 8 + headerLength)));
    // The mask of pixels with any property not 0, then each channel: the masked pixels only
    // for the property channels (header.sparse), every pixel for the others.
    const n = header.width * header.height, channel = {};
    const mask = bytes.subarray(8 + headerLength, 8 + headerLength + Math.ceil(n / 8));
    let offset = 8 + headerLength + 4 * Math.ceil(Math.ceil(n / 8) / 4);
    for (const name of header.channels) {
      if (!header.sparse.includes(name)) {
        channel[name] = new Float32Array(buffer.slice(offset, offset + 4 * n));
        offset += 4 * n;
        continue;
      }
      const packed = new Float32Array(buffer.slice(offset, offset + 4 * header.covered));
      const values = new Float32Array(n);
      for (let i = 0, k = 0; i < n; ++i) if (mask[i >> 3] >> (i & 7) & 1) values[i] = packed[k++];
      channel[name] = values;
      offset += 4 * header.covered;
    }
    return { header, width: header.width, height: header.height, channel };
  }

  // ---- WebGL2: the colour phase ------------------------------------------------------------
  const gl = canvas.getContext('webgl2', { preserveDrawingBuffer: true, antialias: false });
  const VERTEX = `#version 300 es
  in vec2 corner; void main() { gl_Position = vec4(corner, 0.0, 1.0); }`;
  const FRAGMENT = `#version 300 es
  precision highp float; precision highp int; precision highp sampler2D;
  uniform sampler2D A, surfaceW, surfaceT, R, G, B, mapTable, Hsrc, Ssrc, Vsrc;
  uniform int mapCount, mode; uniform bool xrayInvert, hasSurfaces;
  uniform vec2 canvasSize;
  uniform ivec4 source;    // per H, S, V: its own source texture (0, 1, 2), or -1 for a constant
  uniform vec3 lo, hi, constant, exponent, toLo, toHi; uniform bvec3 invertX, logX;
  uniform vec2 hueDegrees; uniform vec3 background;
  out vec4 colour;
  // Each channel reads the property that drives it (M … A or an attribute's, docs/design.md §1b)
  // from a texture of its own, uploaded when the property changes.
  float property(ivec2 p, int k) {
    return k == 0 ? texelFetch(Hsrc, p, 0).r : k == 1 ? texelFetch(Ssrc, p, 0).r : texelFetch(Vsrc, p, 0).r;
  }
  float normalized(int c, float x) {
    float n, l = lo[c], h = hi[c];
    if (logX[c]) n = h > l ? clamp(x > 0.0 ? log(x / l) / log(h / l) : 0.0, 0.0, 1.0) : (x >= l ? 1.0 : 0.0);
    else if (h > l) n = clamp((x - l) / (h - l), 0.0, 1.0);
    else n = x >= l ? 1.0 : 0.0;
    n = invertX[c] ? 1.0 - n : n;
    return toLo[c] + (exponent[c] == 1.0 ? n : pow(n, exponent[c])) * (toHi[c] - toLo[c]);
  }
  vec3 hsv(float h, float s, float v) {
    h = mod(h, 360.0);
    float c = v * s, hp = h / 60.0, x = c * (1.0 - abs(mod(hp, 2.0) - 1.0)), m = v - c;
    int sector = int(hp);
    vec3 rgb = sector == 0 ? vec3(c, x, 0) : sector == 1 ? vec3(x, c, 0) : sector == 2 ? vec3(0, c, x)
             : sector == 3 ? vec3(0, x, c) : sector == 4 ? vec3(x, 0, c) : vec3(c, 0, x);
    return rgb + m;
  }
  vec3 table(float x, float s, float v) {
    float position = clamp(x, 0.0, 1.0) * float(mapCount - 1);
    int i = min(int(position), mapCount - 2);
    float f = position - float(i);
    vec3 a = texelFetch(mapTable, ivec2(i, 0), 0).rgb, b = texelFetch(mapTable, ivec2(i + 1, 0), 0).rgb;
    vec3 base = a + f * (b - a);
    float grey = dot(base, vec3(0.2126, 0.7152, 0.0722));
    return v * (grey + s * (base - grey));
  }
  void main() {
    ivec2 size = textureSize(A, 0);
    ivec2 p = ivec2(floor(gl_FragCoord.x * float(size.x) / canvasSize.x),
                    size.y - 1 - int(floor(gl_FragCoord.y * float(size.y) / canvasSize.y)));
    vec3 s3 = vec3(texelFetch(R, p, 0).r, texelFetch(G, p, 0).r, texelFetch(B, p, 0).r);
    if (mode == 2) { colour = vec4(s3, 1.0); return; }       // shaded by the server
    float a = texelFetch(A, p, 0).r;
    if (mode == 1) { float g = xrayInvert ? a : 1.0 - a; colour = vec4(g, g, g, 1.0); return; }
    vec3 rgb;
    if (!(a > 0.0)) rgb = background;
    else {
      float sat = source.y < 0 ? constant.y : 1.0 - normalized(1, property(p, source.y));
      float val = source.z < 0 ? constant.z : normalized(2, property(p, source.z));
      if (mapCount == 0) {
        float h = source.x < 0 ? constant.x : hueDegrees.x + (hueDegrees.y - hueDegrees.x) * normalized(0, property(p, source.x));
        rgb = hsv(h, sat, val);
      } else {
        float x = source.x < 0 ? constant.x / 360.0 : normalized(0, property(p, source.x));
        rgb = table(x, sat, val);
      }
    }
    if (hasSurfaces) rgb = rgb * (a > 0.0 ? texelFetch(surfaceW, p, 0).r : texelFetch(surfaceT, p, 0).r) + s3;
    colour = vec4(rgb, 1.0);
  }`;
  function compile(type, text) {
    const s = gl.createShader(type);
    gl.shaderSource(s, text);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
    return s;
  }
  const program = gl.createProgram();
  gl.attachShader(program, compile(gl.VERTEX_SHADER, VERTEX));
  gl.attachShader(program, compile(gl.FRAGMENT_SHADER, FRAGMENT));
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(program));
  gl.useProgram(program);
  const quad = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, quad);
  gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, -1, 1, 1, 1]), gl.STATIC_DRAW);
  const corner = gl.getAttribLocation(program, 'corner');
  gl.enableVertexAttribArray(corner);
  gl.vertexAttribPointer(corner, 2, gl.FLOAT, false, 0, 0);
  const u = (name) => gl.getUniformLocation(program, name);
  // R32F textures: A, the surfaces', the shaded RGB and the property each of H, S, V reads
  // (uploaded straight from the frame's arrays), and the map's table.
  const TEXTURES = ['A', 'surfaceW', 'surfaceT', 'R', 'G', 'B', 'mapTable', 'Hsrc', 'Ssrc', 'Vsrc'];
  const textures = TEXTURES.map((name, unit) => {
    const t = gl.createTexture();
    gl.activeTexture(gl.TEXTURE0 + unit);
    gl.bindTexture(gl.TEXTURE_2D, t);
    for (const k of [gl.TEXTURE_MIN_FILTER, gl.TEXTURE_MAG_FILTER]) gl.texParameteri(gl.TEXTURE_2D, k, gl.NEAREST);
    for (const k of [gl.TEXTURE_WRAP_S, gl.TEXTURE_WRAP_T]) gl.texParameteri(gl.TEXTURE_2D, k, gl.CLAMP_TO_EDGE);
    gl.uniform1i(u(name), unit);
    return t;
  });
  function upload(name, width, height, values, format = gl.RED, internal = gl.R32F) {
    gl.activeTexture(gl.TEXTURE0 + TEXTURES.indexOf(name));
    gl.bindTexture(gl.TEXTURE_2D, textures[TEXTURES.indexOf(name)]);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
    gl.texImage2D(gl.TEXTURE_2D, 0, internal, width, height, 0, format, gl.FLOAT, values);
  }
  let uploadedMap = '';
  let uploadedSources = ['', '', ''];
  /// The channels' source textures: the property each of H, S, V reads, uploaded on change.
  function uploadSources(chans) {
    ['Hsrc', 'Ssrc', 'Vsrc'].forEach((name, k) => {
      const c = chans[k];
      if ('constant' in c || uploadedSources[k] === c.property) return;
      const values = frame.channel[c.property] || new Float32Array(frame.width * frame.height);
      upload(name, frame.width, frame.height, values);
      uploadedSources[k] = c.property;
    });
  }
  function uploadMap() {
    if (uploadedMap === color.map) return;
    uploadedMap = color.map;
    const t = info.maps[color.map];
    upload('mapTable', t ? t.length : 1, 1, new Float32Array(t ? t.flat() : [0, 0, 0]), gl.RGB, gl.RGB32F);
  }

  function showFrame(f) {
    frame = f;
    // An automatic look (docs/design.md §3) is chosen by the server from the first full frame;
    // the page takes it as its colour block, which the controls then edit.
    const full = f.width === view.width && f.height === view.height;
    if (lookPending && f.header.color) {
      color = structuredClone(f.header.color);
      delete color.look;
      if (full) {
        lookPending = false;
        rebuildColourControls();
      }
    }
    stats.frames++;
    if (full) stats.fullFrames++;
    const ch = f.channel, zero = new Float32Array(f.width * f.height);
    const sources = { A: ch.A, surfaceW: ch['surface.W'], surfaceT: ch['surface.T'],
                      R: ch.R || ch['surface.R'], G: ch.G || ch['surface.G'], B: ch.B || ch['surface.B'] };
    for (const [name, values] of Object.entries(sources)) upload(name, f.width, f.height, values || zero);
    uploadedSources = ['', '', ''];
    drawColour();
  }

  /// The colour phase: ranges on the CPU (cached sorts), the mapping per pixel on the GPU.
  function drawColour() {
    if (!frame) return;
    const started = performance.now();
    uploadMap();
    const mode = frame.header.channels.includes('R') ? 2 : frame.header.mode === 'xray' ? 1 : 0;
    // Threshold and slice frames come shaded (R, G, B), without M … C to range; x-ray frames
    // are drawn grey from A alone.
    const range = (ch) => (mode === 0 ? C.resolveRange(ch, frame) : [0, 1]);
    const ranges = { hue: range(color.hue), saturation: range(color.saturation), value: range(color.value) };
    const chans = [color.hue, color.saturation, color.value], rs = [ranges.hue, ranges.saturation, ranges.value];
    gl.uniform1i(u('mode'), mode);
    gl.uniform1i(u('xrayInvert'), !!(info.scene.xray && info.scene.xray.invert));
    gl.uniform1i(u('hasSurfaces'), !!frame.channel['surface.W']);
    gl.uniform1i(u('mapCount'), info.maps[color.map] ? info.maps[color.map].length : 0);
    gl.uniform2f(u('canvasSize'), canvas.width, canvas.height);
    uploadSources(chans);
    gl.uniform4i(u('source'), ...chans.map((c, k) => ('constant' in c ? -1 : k)), 0);
    gl.uniform3f(u('lo'), ...rs.map((r) => r[0]));
    gl.uniform3f(u('hi'), ...rs.map((r) => r[1]));
    gl.uniform3f(u('constant'), ...chans.map((c) => ('constant' in c ? c.constant : 0)));
    gl.uniform3i(u('invertX'), ...chans.map((c) => (c.invert ? 1 : 0)));
    gl.uniform3i(u('logX'), ...chans.map((c) => (c.scale === 'log' ? 1 : 0)));
    gl.uniform3f(u('exponent'), ...chans.map((c) => (c.exponent === undefined ? 1 : c.exponent)));
    gl.uniform3f(u('toLo'), ...chans.map((c) => (c.to ? c.to[0] : 0)));
    gl.uniform3f(u('toHi'), ...chans.map((c) => (c.to ? c.to[1] : 1)));
    gl.uniform2f(u('hueDegrees'), color.hue_degrees[0], color.hue_degrees[1]);
    gl.uniform3f(u('background'), ...color.background);
    gl.viewport(0, 0, canvas.width, canvas.height);
    gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);
    gl.finish();
    stats.remaps.push(performance.now() - started);
    readouts.forEach((r) => r());
    drawLegend(mode === 0 ? C.legendScale(color, ranges, frame.header.units, info.maps[color.map]) : null);
  }

  function drawLegend(scale) {
    const g = legendCanvas.getContext('2d'), w = legendCanvas.width, h = legendCanvas.height;
    g.clearRect(0, 0, w, h);
    if (!scale) return;
    const barLeft = 12, barWidth = w - 24;
    for (let x = 0; x < barWidth; ++x) {
      const rgb = scale.colourAt(x / (barWidth - 1)).map((c) => Math.round(255 * Math.min(1, Math.max(0, c))));
      g.fillStyle = `rgb(${rgb.join(',')})`;
      g.fillRect(barLeft + x, 4, 1, 16);
    }
    g.fillStyle = '#e6e6e6';
    g.font = '11px system-ui, sans-serif';
    g.textAlign = 'center';
    for (const [f, v] of scale.ticks) {
      const x = barLeft + f * (barWidth - 1);
      g.fillRect(x, 20, 1, 4);
      const label = C.tickLabel(v), half = g.measureText(label).width / 2 + 1;
      g.fillText(label, Math.min(w - half, Math.max(half, x)), 36);  // whole, inside the canvas
    }
    g.fillText(scale.caption, w / 2, 54);
  }

  // ---- controls ----------------------------------------------------------------------------
  function status(text, error) { statusLine.textContent = text; statusLine.classList.toggle('error', !!error); }
  function bindRange(id, get, set, show) {
    const input = $(id), out = $(id + '-out');
    input.value = get();
    const update = () => { if (out) out.textContent = show(); };
    update();
    input.addEventListener('input', () => { set(Number(input.value)); update(); gesture(); });
  }
  function buildControls() {
    $('file').textContent = info.file;
    const sceneOnly = ['camera-controls', 'model-controls'];
    if (info.kind !== 'scene') sceneOnly.forEach((id) => $(id).classList.add('hidden'));
    // model
    const tauLog = () => Math.log10(view.tau), gammaLog = () => Math.log10(view.gamma);
    bindRange('tau', tauLog, (v) => { view.tau = Number(Math.pow(10, v).toPrecision(4)); }, () => view.tau);
    bindRange('gamma', gammaLog, (v) => { view.gamma = Number(Math.pow(10, v).toPrecision(4)); }, () => view.gamma);
    bindRange('step', () => view.step, (v) => { view.step = v; }, () => view.step);
    const [rlo, rhi] = info.range || [0, 1];
    const thr = $('threshold');
    thr.min = rlo; thr.max = rhi; thr.step = (rhi - rlo) / 1000 || 0.001;
    bindRange('threshold', () => view.threshold, (v) => { view.threshold = v; }, () => Number(view.threshold.toPrecision(4)));
    const modeSelect = $('mode');
    modeSelect.value = view.mode;
    const showMode = () => {
      document.querySelectorAll('.threshold').forEach((e) => e.classList.toggle('hidden', view.mode !== 'threshold'));
      document.querySelectorAll('.slice').forEach((e) => e.classList.toggle('hidden', view.mode !== 'slice'));
    };
    showMode();
    modeSelect.addEventListener('change', () => { view.mode = modeSelect.value; showMode(); refresh(); });
    $('slice-axis').addEventListener('change', (e) => { view.sliceAxis = e.target.value; refresh(); });
    $('slice-at').addEventListener('input', (e) => { view.sliceAt = Number(e.target.value); gesture(); });
    $('clip-axis').addEventListener('change', (e) => { view.clip = e.target.value; refresh(); });
    $('clip-at').addEventListener('input', (e) => { view.clipAt = Number(e.target.value); if (view.clip !== 'scene' && view.clip !== 'none') gesture(); });
    const lights = $('lights');
    lights.checked = Array.isArray(info.scene.lights) && info.scene.lights.length > 0;
    lights.addEventListener('change', () => { view.lights = lights.checked; refresh(); });
    const size = $('size');
    const sizes = [[info.width, info.height], ...[[128, 128], [256, 256], [512, 512], [1024, 1024]]
      .filter(([w, h]) => w !== info.width || h !== info.height)];  // the scene's size once
    sizes.forEach(([w, h], k) => { const o = document.createElement('option'); o.value = `${w}x${h}`; o.textContent = k ? `${w}×${h}` : `${w}×${h} (scene)`; size.append(o); });
    size.value = `${view.width}x${view.height}`;
    size.addEventListener('change', () => { [view.width, view.height] = size.value.split('x').map(Number); resizeCanvas(); refresh(); });
    // colour
    const map = $('map');
    Object.keys(info.maps).forEach((name) => { const o = document.createElement('option'); o.textContent = name; map.append(o); });
    map.value = color.map;
    map.addEventListener('change', () => { color.map = map.value; showHue(); recolour(); });
    const hueLow = $('hue-low'), hueHigh = $('hue-high');
    hueLow.value = color.hue_degrees[0]; hueHigh.value = color.hue_degrees[1];
    const hue = () => { color.hue_degrees = [Number(hueLow.value), Number(hueHigh.value)]; recolour(); };
    hueLow.addEventListener('input', hue); hueHigh.addEventListener('input', hue);
    showHue();
    for (const role of ['hue', 'saturation', 'value']) buildChannel(role);
  }
  function buildDataControls() {
    if (info.kind !== 'scene' || !info.histogram) { $('data-controls').classList.add('hidden'); return; }
    density = D.create($('histogram'), info, () => { showDensity(); gesture(); });
    const mode = $('density-mode'), lo = $('range-lo'), hi = $('range-hi');
    mode.value = density.state().mode;
    mode.addEventListener('change', () => density.setMode(mode.value));
    const typed = () => {
      if (!density.setRange(Number(lo.value), Number(hi.value))) status('range: lo must be below hi', true);
    };
    lo.addEventListener('change', typed);
    hi.addEventListener('change', typed);
    $('density-reset').addEventListener('click', () => density.reset());
    showDensity();
  }
  function showDensity() {
    const s = density.state();
    $('density-mode').value = s.mode;  // Reset may bring the other mode back
    $('range-lo').value = Number(s.range[0].toPrecision(6));
    $('range-hi').value = Number(s.range[1].toPrecision(6));
    document.querySelectorAll('.range-only').forEach((e) => e.classList.toggle('hidden', s.mode !== 'range'));
    $('density-hint').textContent = s.mode === 'range'
      ? 'drag a handle: ρ rises from 0 at lo to 1 at hi'
      : `${s.knots.length} knots: press to add, drag to move, double-click to remove`;
  }
  /// The hue's degrees apply to the hsv ramp only: a named map has its own colours.
  function showHue() { $('hue-range').classList.toggle('hidden', !!info.maps[color.map]); }
  /// The units the legend shows (colour.js toUnits): the last frame's, or the saved image's.
  const legendUnits = () => (frame ? frame.header.units : info.units);
  function rebuildColourControls() {
    $('channels').replaceChildren();
    readouts.length = 0;
    for (const role of ['hue', 'saturation', 'value']) buildChannel(role);
    $('map').value = color.map;
    $('hue-low').value = color.hue_degrees[0]; $('hue-high').value = color.hue_degrees[1];
    showHue();
  }
  function buildChannel(role) {
    const node = $('channel-template').content.firstElementChild.cloneNode(true);
    node.id = 'channel-' + role;
    node.querySelector('legend').textContent = role;
    const q = (cls) => node.querySelector('.' + cls);
    // The properties (the server's table), then the attributes' properties, then "constant".
    const sources = [...(info.properties || []).map((p) => [p.name, p.label]),
                     ...(info.attributes || []).map((name) => [name, name])];
    for (const [value, label] of sources) {
      const option = document.createElement('option');
      option.value = value;
      option.textContent = label;
      q('source').insertBefore(option, q('source').querySelector('option[value="constant"]'));
    }
    const ch = () => color[role];
    const show = () => {
      const c = ch(), isConstant = 'constant' in c;
      const mode = isConstant ? '' : c.percentile ? 'percentile' : c.range ? 'fixed' : 'image';
      q('source').value = isConstant ? 'constant' : c.property;
      q('constant').value = isConstant ? c.constant : '';
      q('range-mode').value = mode || 'image';
      node.querySelectorAll('.constant-only').forEach((e) => e.classList.toggle('hidden', !isConstant));
      node.querySelectorAll('.property-only').forEach((e) => e.classList.toggle('hidden', isConstant));
      node.querySelectorAll('.percentile-only').forEach((e) => e.classList.toggle('hidden', mode !== 'percentile'));
      node.querySelectorAll('.fixed-only').forEach((e) => e.classList.toggle('hidden', mode !== 'fixed'));
      if (mode === 'percentile') { q('pct-lo').value = c.percentile[0]; q('pct-hi').value = c.percentile[1]; }
      // A fixed range is typed in the legend's units (the field's for M), kept as the property's.
      const shown = (v) => Number(C.toUnits(c.property, v, legendUnits()).toPrecision(6));
      if (mode === 'fixed') { q('fixed-lo').value = shown(c.range[0]); q('fixed-hi').value = shown(c.range[1]); }
      readout();
      if (!isConstant) { q('invert').checked = !!c.invert; q('log').checked = c.scale === 'log'; }
    };
    const property = () => { const c = ch(); return { property: c.property || 'M', invert: !!c.invert, scale: c.scale || 'linear' }; };
    q('source').addEventListener('change', (e) => {
      const v = e.target.value;
      color[role] = v === 'constant' ? { constant: role === 'hue' ? 0 : 1 } : Object.assign(property(), { property: v });
      show(); recolour();
    });
    q('constant').addEventListener('input', (e) => { color[role] = { constant: Number(e.target.value) }; recolour(); });
    q('range-mode').addEventListener('change', (e) => {
      const c = property();
      if (e.target.value === 'percentile') c.percentile = [0, 100];
      if (e.target.value === 'fixed') { const r = frame ? C.resolveRange(ch(), frame) : [0, 1]; c.range = r[1] > r[0] ? r : [r[0], r[0] + 1]; }
      color[role] = c; show(); recolour();
    });
    const pct = () => {
      let lo = Number(q('pct-lo').value), hi = Number(q('pct-hi').value);
      if (!(hi > lo)) hi = Math.min(100, lo + 0.5), lo = hi - 0.5;
      color[role] = Object.assign(property(), { percentile: [lo, hi] });
      readout();
      recolour();
    };
    q('pct-lo').addEventListener('input', pct); q('pct-hi').addEventListener('input', pct);
    /// The percentiles' readouts: the rank and the value it picks, in the legend's units.
    function readout() {
      const c = ch();
      if (!c.percentile) return;
      const r = frame && !frame.header.channels.includes('R') ? C.resolveRange(c, frame) : null;
      const text = (k) => `${c.percentile[k]} %` +
        (r ? ' = ' + C.tickLabel(C.toUnits(c.property, r[k], legendUnits())) : '');
      q('pct-lo-out').textContent = text(0);
      q('pct-hi-out').textContent = text(1);
    }
    readouts.push(readout);
    const fixed = () => {
      const name = ch().property, units = legendUnits();
      const lo = C.fromUnits(name, Number(q('fixed-lo').value), units);
      const hi = C.fromUnits(name, Number(q('fixed-hi').value), units);
      if (hi > lo) { color[role] = Object.assign(property(), { range: [lo, hi] }); recolour(); }
    };
    q('fixed-lo').addEventListener('change', fixed); q('fixed-hi').addEventListener('change', fixed);
    q('invert').addEventListener('change', (e) => { ch().invert = e.target.checked; recolour(); });
    q('log').addEventListener('change', (e) => { ch().scale = e.target.checked ? 'log' : 'linear'; recolour(); });
    $('channels').append(node);
    show();
  }
  const readouts = [];  // the channels' percentile readouts, refreshed with every frame
  /// A colour change: the GPU again, no request; only modes the server shades re-render.
  function recolour() {
    if (frame && frame.header.channels.includes('R')) refresh();
    else drawColour();
  }
  function resizeCanvas() { canvas.width = view.width; canvas.height = view.height; legendCanvas.width = 640; }

  // ---- keep what you found -----------------------------------------------------------------
  async function download(format) {
    const response = await api('/api/export?format=' + format, { method: 'POST', body: JSON.stringify({ patch: viewPatch(1) }) });
    if (!response.ok) { status((await response.json()).error, true); return; }
    const url = URL.createObjectURL(await response.blob());
    const a = document.createElement('a');
    a.href = url;
    a.download = 'fieldray-view.' + format;
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  }
  for (const format of ['json', 'png', 'exr']) $('save-' + format).addEventListener('click', () => download(format));

  // ---- start -------------------------------------------------------------------------------
  async function start() {
    const response = await api('/api/info');
    info = await response.json();
    if (!response.ok) throw new Error(info.error);
    C.useProperties(info.properties || []);
    color = structuredClone(info.color);
    lookPending = color.look === 'auto';
    camera = info.camera ? structuredClone(info.camera) : null;
    view.width = Number(params.get('width')) || info.width;
    view.height = Number(params.get('height')) || info.height;
    view.mode = info.mode;
    Object.assign(view, { tau: info.model.tau, gamma: info.model.gamma, step: info.model.step });
    const t = info.scene.threshold;
    view.threshold = t && typeof t.value === 'number' ? t.value : info.range ? 0.5 * (info.range[0] + info.range[1]) : 0.5;
    resizeCanvas();
    buildControls();
    buildDataControls();
    refresh();
  }
  const ready = start().catch((e) => { status(e.message, true); throw e; });

  /// For tests and the console: the state, the pixels as drawn, the scene a save would write.
  window.fieldrayViewer = {
    ready, stats,
    idle: () => !inflight && !queued && !refineTimerPending(),
    pixels() {
      const out = new Uint8Array(4 * canvas.width * canvas.height);
      gl.readPixels(0, 0, canvas.width, canvas.height, gl.RGBA, gl.UNSIGNED_BYTE, out);
      return { width: canvas.width, height: canvas.height, rgba: Array.from(out) };
    },
    patch: () => viewPatch(1),
    density: () => (density ? density.state() : null),
    units: () => legendUnits(),
    frameSize: () => (frame ? [frame.width, frame.height] : null),
    covered: () => (frame ? frame.header.covered / (frame.width * frame.height) : 0),
  };
  function refineTimerPending() { return performance.now() < refineDue; }
})();
