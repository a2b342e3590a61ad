// Browser test of `fieldray view` (README "Explore in the browser"): Debian's Chromium, headless,
// driven by playwright-core. It checks the canvas against `fieldray render` + `fieldray color`
// (within 1/255), that a drag re-renders and a colour control does not, the downloads, the
// refusals (400/404) and a clean stop on SIGINT, and measures the round trips it reports.
// Usage: node viewer_test.mjs FIELDRAY_BINARY SOURCE_DIR OUT_DIR
import { chromium } from 'playwright-core';
import { spawn, execFileSync } from 'node:child_process';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import net from 'node:net';
import path from 'node:path';

const [binary, sourceDir, outDir] = process.argv.slice(2);
if (!fs.existsSync(path.join(sourceDir, '../shared/data/vdb/smoke.vdb'))) {
  console.log('viewer_test: skipped: ../shared/data/vdb/smoke.vdb is absent');
  process.exit(77);  // ctest's SKIP_RETURN_CODE
}
fs.mkdirSync(outDir, { recursive: true });
const log = (...a) => console.log('viewer_test:', ...a);
const median = (v) => { const s = [...v].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };

/// Starts `fieldray view FILE --port 0` and resolves with the process and its URL.
function startViewer(file) {
  const child = spawn(binary, ['view', file, '--port', '0', '-q'], { cwd: sourceDir, stdio: ['ignore', 'ignore', 'pipe'] });
  let stderr = '';
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('viewer did not start: ' + stderr)), 60000);
    child.stderr.on('data', (d) => {
      stderr += d;
      const m = stderr.match(/at (http:\/\/127\.0\.0\.1:\d+\/)\?token=([0-9a-f]{32})/);
      if (m) { clearTimeout(timer); resolve({ child, url: m[1], token: m[2], page: m[1] + '?token=' + m[2], stderr: () => stderr }); }
    });
    child.on('exit', (code) => reject(new Error(`viewer exited ${code}: ${stderr}`)));
  });
}
function stopViewer(viewer) {
  return new Promise((resolve) => {
    const timer = setTimeout(() => { viewer.child.kill('SIGKILL'); resolve(-1); }, 5000);
    viewer.child.removeAllListeners('exit');
    viewer.child.on('exit', (code) => { clearTimeout(timer); resolve(code); });
    viewer.child.kill('SIGINT');
  });
}
function fieldray(...args) { execFileSync(binary, args, { cwd: outDir, stdio: ['ignore', 'ignore', 'inherit'] }); }

/// RGB bytes, top row first, of an image file (converted by OpenImageIO's oiiotool).
function readRgb(file) {
  const ppm = path.join(outDir, 'reference.ppm');
  execFileSync('oiiotool', [file, '--ch', 'R,G,B', '-d', 'uint8', '-o', ppm]);
  const bytes = fs.readFileSync(ppm);
  const header = bytes.toString('latin1', 0, 64).match(/^P6\s+(\d+)\s+(\d+)\s+255\s/);
  return { width: Number(header[1]), height: Number(header[2]), rgb: bytes.subarray(header[0].length) };
}
/// The canvas as drawn (gl.readPixels: bottom row first), as RGB top row first.
async function canvasRgb(page) {
  const p = await page.evaluate(() => window.fieldrayViewer.pixels());
  const rgb = new Uint8Array(3 * p.width * p.height);
  for (let y = 0; y < p.height; ++y)
    for (let x = 0; x < p.width; ++x)
      for (let c = 0; c < 3; ++c) rgb[3 * (y * p.width + x) + c] = p.rgba[4 * ((p.height - 1 - y) * p.width + x) + c];
  return { width: p.width, height: p.height, rgb };
}
function maxDifference(a, b) {
  assert.equal(a.width, b.width);
  let worst = 0;
  for (let y = 0; y < a.height; ++y)  // b may have legend rows below the data
    for (let i = 0; i < 3 * a.width; ++i) worst = Math.max(worst, Math.abs(a.rgb[3 * a.width * y + i] - b.rgb[3 * b.width * y + i]));
  return worst;
}
function changedPixels(a, b) { let n = 0; for (let i = 0; i < a.rgb.length; ++i) n += a.rgb[i] !== b.rgb[i]; return n; }
async function settle(page) {
  await page.waitForFunction(() => window.fieldrayViewer.stats.fullFrames > 0 && window.fieldrayViewer.idle(), null, { timeout: 60000, polling: 50 });
}
/// Sets a control's value as a user would, with its input and change events.
async function setControl(page, selector, value) {
  await page.evaluate(([s, v]) => {
    const e = document.querySelector(s);
    e.value = v;
    e.dispatchEvent(new Event('input', { bubbles: true }));
    e.dispatchEvent(new Event('change', { bubbles: true }));
  }, [selector, value]);
}
async function clickDownload(page, button, file) {
  const [download] = await Promise.all([page.waitForEvent('download'), page.click(button)]);
  await download.saveAs(path.join(outDir, file));
  return path.join(outDir, file);
}
function rawGet(viewer, requestPath) {  // a request line exactly as given (fetch would normalise "..")
  const { hostname, port } = new URL(viewer.url);
  return new Promise((resolve, reject) => {
    const socket = net.connect(Number(port), hostname, () => socket.write(`GET ${requestPath} HTTP/1.1\r\nHost: ${hostname}:${port}\r\nX-Fieldray-Token: ${viewer.token}\r\nConnection: close\r\n\r\n`));
    let data = '';
    socket.on('data', (d) => { data += d; });
    socket.on('end', () => resolve(Number(data.split(' ')[1])));
    socket.on('error', reject);
  });
}

const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
         '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
});
const figures = {};
let viewer = await startViewer('scenes/smoke.json');
try {
  const page = await browser.newPage({ acceptDownloads: true, viewport: { width: 1040, height: 900 } });
  const renders = [];
  page.on('request', (r) => { if (r.url().endsWith('/api/render')) renders.push(r.url()); });
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(viewer.page + '&width=256&height=256');
  await page.evaluate(() => window.fieldrayViewer.ready);
  await settle(page);
  // Legend tick labels stay short: exponent form for small and large values.
  const labels = await page.evaluate(() => [1.01e-5, 0.0123, 0, 2.5, 123456, -4e-7].map(window.FieldrayColour.tickLabel));
  assert.deepEqual(labels, ['1.01e-5', '0.0123', '0', '2.5', '1.23e5', '-4e-7']);

  // 1. The canvas equals render + color for the same settings.
  const sceneFile = await clickDownload(page, '#save-json', 'viewer-scene.json');
  const scene = JSON.parse(fs.readFileSync(sceneFile, 'utf8'));
  assert.equal(scene.image.width, 256);
  assert.ok(path.isAbsolute(scene.field.file), 'the saved scene names its data by absolute path');
  fieldray('render', sceneFile, '-q', '-o', 'props.exr');
  fieldray('color', 'props.exr', '-o', 'reference.png');
  let shown = await canvasRgb(page);
  figures.initialMaxDifference = maxDifference(shown, readRgb(path.join(outDir, 'reference.png')));
  assert.ok(figures.initialMaxDifference <= 1, `canvas vs render+color: ${figures.initialMaxDifference}/255`);
  assert.ok(changedPixels(shown, { rgb: new Uint8Array(shown.rgb.length) }) > 1000, 'the canvas is not black');
  await page.evaluate(() => window.scrollTo(0, 0));
  await page.screenshot({ path: path.join(outDir, 'viewer.png') });  // the README's picture

  // 2. Colour controls re-map on the GPU: no render request, the same pixels as `fieldray color`.
  const before = renders.length;
  await setControl(page, '#channel-value .pct-hi', '90');
  await setControl(page, '#map', 'viridis');
  assert.equal(renders.length, before, 'a colour control made a render request');
  const recoloured = await canvasRgb(page);
  assert.ok(changedPixels(recoloured, shown) > 1000, 'the colour control changed the picture');
  const lowPercentile = scene.color.value.percentile[0];  // the scene's, which the slider keeps
  fieldray('color', 'props.exr', '--set', `color.value.percentile=[${lowPercentile},90]`, '--set', 'color.map="viridis"', '-o', 'reference-viridis.png');
  figures.recolouredMaxDifference = maxDifference(recoloured, readRgb(path.join(outDir, 'reference-viridis.png')));
  assert.ok(figures.recolouredMaxDifference <= 1, `recoloured canvas vs fieldray color: ${figures.recolouredMaxDifference}/255`);
  const remap = await page.evaluate(() => {
    const slider = document.querySelector('#channel-value .pct-hi'), times = [];
    for (let k = 0; k < 30; ++k) {
      const t0 = performance.now();
      slider.value = String(80 + (k % 20));
      slider.dispatchEvent(new Event('input', { bubbles: true }));
      times.push(performance.now() - t0);
    }
    return times;
  });
  figures.remapMedianMs = median(remap);
  assert.equal(renders.length, before, 'the slider sweep made a render request');

  // 3. A drag orbits: the camera changes, the server renders, the picture changes.
  const eye0 = (await page.evaluate(() => window.fieldrayViewer.patch())).camera.eye;
  await page.locator('#image').scrollIntoViewIfNeeded();  // the download buttons scrolled the page
  const box = await page.locator('#image').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  for (let k = 1; k <= 8; ++k) await page.mouse.move(cx + 8 * k, cy + 2 * k);
  await page.mouse.up();
  await settle(page);
  const eye1 = (await page.evaluate(() => window.fieldrayViewer.patch())).camera.eye;
  assert.ok(Math.hypot(eye1[0] - eye0[0], eye1[1] - eye0[1], eye1[2] - eye0[2]) > 0.1, 'the drag moved the camera');
  assert.ok(renders.length > before, 'the drag made render requests');
  const orbited = await canvasRgb(page);
  assert.ok(changedPixels(orbited, recoloured) > 1000, 'the drag changed the picture');

  // 4. Orbit round trips at 256²: full frames after each small drag, previews during it.
  await page.evaluate(() => { window.fieldrayViewer.stats.roundTrips.length = 0; });
  for (let k = 0; k < 12; ++k) {
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    for (let j = 1; j <= 4; ++j) await page.mouse.move(cx + 5 * j, cy);
    await page.mouse.up();
    await settle(page);
  }
  const trips = await page.evaluate(() => window.fieldrayViewer.stats.roundTrips);
  figures.orbitFullMedianMs = median(trips.filter((t) => t.full).map((t) => t.ms));
  figures.orbitPreviewMedianMs = median(trips.filter((t) => !t.full).map((t) => t.ms));
  figures.orbitFullFrames = trips.filter((t) => t.full).length;
  figures.orbitFull_serverMs = median(trips.filter((t) => t.full).map((t) => t.serverMs));
  for (const key of ['receivedMs', 'decodeMs', 'showMs', 'colourMs'])
    figures['orbitFull_' + key] = median(trips.filter((t) => t.full).map((t) => t[key]));
  figures.coveredFraction = await page.evaluate(() => window.fieldrayViewer.covered());

  // 5. Keep what you found: the saved scene renders to the saved EXR, bit for bit.
  const savedScene = await clickDownload(page, '#save-json', 'orbited-scene.json');
  const savedExr = await clickDownload(page, '#save-exr', 'orbited.exr');
  const savedPng = await clickDownload(page, '#save-png', 'orbited.png');
  fieldray('render', savedScene, '-q', '-o', 'orbited-render.exr');
  execFileSync('idiff', ['-fail', '0', '-warn', '0', savedExr, path.join(outDir, 'orbited-render.exr')]);
  assert.ok(maxDifference(await canvasRgb(page), readRgb(savedPng)) <= 1, 'the saved PNG is the canvas');

  // 5b. The data editor: the histogram's range handles and transfer knots, dragged with the
  // mouse, re-trace; what renders is what a saved scene renders (render + color, ≤ 1/255).
  // Canvas pixel (x, y) in the viewport now (a click elsewhere may have scrolled the page).
  const at = async (x, y) => {
    await page.locator('#histogram').scrollIntoViewIfNeeded();
    const b = await page.locator('#histogram').boundingBox();
    return [b.x + x * b.width / 300, b.y + y * b.height / 110];
  };
  const startDensity = await page.evaluate(() => window.fieldrayViewer.density());
  assert.equal(startDensity.mode, 'range');
  let requests = renders.length;
  await page.mouse.move(...(await at(294, 50)));
  await page.mouse.down();  // the nearer handle (hi) jumps to the pointer and follows it
  await page.mouse.move(...(await at(200, 50)), { steps: 4 });
  await page.mouse.move(...(await at(150, 50)), { steps: 4 });
  await page.mouse.up();
  await settle(page);
  assert.ok(renders.length > requests, 'a range edit re-traces');
  const ranged = await page.evaluate(() => window.fieldrayViewer.patch().field);
  assert.equal(ranged.transfer, null);
  assert.equal(ranged.range[0], startDensity.range[0], 'the low end stays');
  assert.ok(ranged.range[1] < startDensity.range[1], `hi ${ranged.range[1]} below ${startDensity.range[1]}`);
  const checkSaved = async (name) => {
    const file = await clickDownload(page, '#save-json', name + '.json');
    fieldray('render', file, '-q', '-o', name + '.exr');
    fieldray('color', name + '.exr', '-o', name + '.png');
    return maxDifference(await canvasRgb(page), readRgb(path.join(outDir, name + '.png')));
  };
  figures.rangeEditMaxDifference = await checkSaved('range-edit');
  assert.ok(figures.rangeEditMaxDifference <= 1, `range edit vs render: ${figures.rangeEditMaxDifference}/255`);
  await setControl(page, '#density-mode', 'transfer');
  await page.mouse.click(...(await at(200, 20)));  // a new knot between the two ends, high up
  await settle(page);
  const knots = (await page.evaluate(() => window.fieldrayViewer.patch().field)).transfer;
  assert.equal(knots.length, 3, JSON.stringify(knots));
  assert.ok(knots[0][0] < knots[1][0] && knots[1][0] < knots[2][0], 'knots stay in value order');
  assert.ok(Math.abs(knots[1][1] - (110 - 6 - 20) / 98) < 0.03, `rho ${knots[1][1]}`);
  figures.transferEditMaxDifference = await checkSaved('transfer-edit');
  assert.ok(figures.transferEditMaxDifference <= 1, `transfer edit vs render: ${figures.transferEditMaxDifference}/255`);
  await page.mouse.dblclick(...(await at(200, 20)));
  await settle(page);
  assert.equal((await page.evaluate(() => window.fieldrayViewer.patch().field)).transfer.length, 2, 'double-click removes');
  await page.click('#density-reset');
  await settle(page);
  assert.deepEqual((await page.evaluate(() => window.fieldrayViewer.patch().field)).range, startDensity.range);

  // 5b. A 512² frame, progressively: its preview first, shown at the canvas's size, then the
  // full frame (which takes 0.25–0.55 s on a 2-core machine).
  await page.evaluate(() => { window.fieldrayViewer.stats.roundTrips.length = 0; });
  await setControl(page, '#size', '512x512');
  await settle(page);
  const sized = await page.evaluate(() => window.fieldrayViewer.stats.roundTrips);
  assert.ok(sized.length >= 2 && !sized[0].full && sized[0].width < 512 && sized[sized.length - 1].full &&
            sized[sized.length - 1].width === 512, 'the preview, then the full frame: ' + JSON.stringify(sized));
  figures.size512PreviewMs = sized[0].ms;
  figures.size512FullMs = sized[sized.length - 1].ms;
  await setControl(page, '#size', '256x256');
  await settle(page);

  // 5c. Every mode and every control, as a user touches them: each changes the canvas (a
  // re-trace where the server must, a GPU re-map where it need not) and the page shows no error.
  const statusText = () => page.evaluate(() => [document.querySelector('#status').textContent,
                                                document.querySelector('#status').classList.contains('error')]);
  const touch = async (what, act, { retrace = null, least = 100 } = {}) => {
    await settle(page);
    const was = await canvasRgb(page), n = renders.length;
    const colourWas = JSON.stringify(await page.evaluate(() => window.fieldrayViewer.patch().color));
    await act();
    await settle(page);
    const now = await canvasRgb(page);
    const changed = changedPixels(now, was);
    assert.ok(changed >= least, `${what}: ${changed} channel values changed (colour ${colourWas} → ` +
              JSON.stringify(await page.evaluate(() => window.fieldrayViewer.patch().color)) + ')');
    if (retrace !== null) assert.equal(renders.length > n, retrace, `${what}: re-traced ${renders.length > n}`);
    assert.deepEqual(pageErrors, [], what);
    const [text, error] = await statusText();
    assert.ok(!error, `${what}: the status line shows an error: ${text}`);
    figures.controls = (figures.controls || 0) + 1;
    return now;
  };
  const set = (selector, value, options) => touch(`${selector}=${value}`, () => setControl(page, selector, value), options);
  const click = (selector, options) => touch(`click ${selector}`, () => page.click(selector), options);
  // the density editor's Reset above brought back the range mode, and its menu says so
  assert.equal(await page.locator('#density-mode').inputValue(), 'range');
  const sizeValues = await page.evaluate(() => [...document.querySelectorAll('#size option')].map((o) => o.value));
  assert.equal(new Set(sizeValues).size, sizeValues.length, 'the size menu lists each size once: ' + sizeValues);
  await set('#mode', 'threshold', { retrace: true });
  const thresholdScene = await clickDownload(page, '#save-json', 'threshold-mode.json');
  fieldray('render', thresholdScene, '-q', '-o', 'threshold-mode.png');  // shaded as traced: no `color`
  figures.thresholdMaxDifference = maxDifference(await canvasRgb(page), readRgb(path.join(outDir, 'threshold-mode.png')));
  assert.ok(figures.thresholdMaxDifference <= 1, `threshold canvas vs render: ${figures.thresholdMaxDifference}/255`);
  await set('#threshold', String(await page.evaluate(() => {
    const t = document.querySelector('#threshold');
    return Number(t.min) + 0.25 * (Number(t.max) - Number(t.min));
  })), { retrace: true });
  await set('#mode', 'slice', { retrace: true });
  await set('#slice-axis', 'x', { retrace: true });
  await set('#slice-at', '0.3', { retrace: true });
  await set('#mode', 'xray', { retrace: true });
  await set('#mode', 'emitter', { retrace: true });
  await set('#clip-axis', 'x', { retrace: true });
  await set('#clip-at', '0.35', { retrace: true });
  await set('#clip-axis', 'none', { retrace: true });
  await click('#lights', { retrace: true });
  await click('#lights', { retrace: true });
  await set('#tau', '-1', { retrace: true, least: 1 });  // percentile colour ranges absorb much of τ
  await set('#gamma', '-0.3', { retrace: true, least: 1 });
  await set('#step', '1.5', { retrace: true, least: 1 });
  await set('#map', 'hsv', { retrace: false });
  assert.ok(await page.locator('#hue-range').isVisible(), 'the hue degrees show for the hsv ramp');
  await set('#hue-low', '120', { retrace: false });
  await set('#map', 'viridis', { retrace: false });
  assert.ok(await page.locator('#hue-range').isHidden(), 'a named map hides the hue degrees');
  await set('#channel-value .range-mode', 'percentile', { retrace: false });
  await set('#channel-value .pct-lo', '20', { retrace: false });
  const readout = await page.locator('#channel-value .pct-lo-out').textContent();
  assert.match(readout, /^20 % = \S+/, 'the percentile slider reads out its rank and value');
  await set('#channel-hue .range-mode', 'fixed', { retrace: false, least: 0 });  // fixed at the range it had
  // a fixed range of M is typed in the field's units, as the legend labels them
  const units = await page.evaluate(() => window.fieldrayViewer.units());
  const hueRange = await page.evaluate(() => window.fieldrayViewer.patch().color.hue.range);
  const typedLo = Number(await page.locator('#channel-hue .fixed-lo').inputValue());
  assert.ok(Math.abs(typedLo - (units.fieldLo + hueRange[0] * (units.fieldHi - units.fieldLo))) <=
            1e-5 * Math.max(1, Math.abs(typedLo)), `lo ${typedLo} in field units`);
  await set('#channel-hue .fixed-hi', String(units.fieldLo + 0.5 * (units.fieldHi - units.fieldLo)), { retrace: false });
  assert.ok(Math.abs((await page.evaluate(() => window.fieldrayViewer.patch().color.hue.range))[1] - 0.5) < 1e-6,
            'the typed field value is kept as the property M');
  await click('#channel-hue .invert', { retrace: false });
  await click('#channel-hue .log', { retrace: false });
  await set('#channel-saturation .source', 'constant', { retrace: false });
  await set('#channel-saturation .constant', '0.3', { retrace: false });
  await set('#channel-value .source', 'D', { retrace: false });
  await click('#reset', { retrace: true });
  figures.everyControlMaxDifference = await checkSaved('every-control');
  assert.ok(figures.everyControlMaxDifference <= 1, `after every control, canvas vs render: ${figures.everyControlMaxDifference}/255`);

  // 6. Refusals: malformed body, a data-bearing key, paths outside the assets; the server lives.
  const post = (body) => fetch(viewer.url + 'api/render', { method: 'POST', body, headers: { 'X-Fieldray-Token': viewer.token } }).then((r) => r.status);
  assert.equal(await post('{"patch":'), 400);
  assert.equal(await post('{"patch":{"field":{"file":"/etc/passwd"}}}'), 400);
  assert.equal(await post('{"patch":{"output":"/tmp/x.png"}}'), 400);
  assert.equal(await post('{"patch":{"image":{"width":100000,"height":100000}}}'), 400);
  assert.equal(await post('[' .repeat(100000)), 400);
  assert.ok([400, 404].includes(await rawGet(viewer, '/../../etc/passwd')), '.. path');
  assert.ok([400, 404].includes(await rawGet(viewer, '/%2e%2e/%2e%2e/etc/passwd')), 'encoded .. path');
  assert.equal(await rawGet(viewer, '/api/info'), 200, 'the server is alive');

  assert.deepEqual(pageErrors, []);
  assert.equal(await stopViewer(viewer), 0, 'SIGINT stops the server cleanly');

  // 7. A saved property image: colour only, no camera.
  viewer = await startViewer(path.join(outDir, 'props.exr'));
  const props = await browser.newPage();
  const propRenders = [];
  props.on('request', (r) => { if (r.url().endsWith('/api/render')) propRenders.push(1); });
  await props.goto(viewer.page);
  await props.evaluate(() => window.fieldrayViewer.ready);
  await settle(props);
  assert.ok(await props.locator('#camera-controls').isHidden(), 'no camera for a property image');
  const n = propRenders.length;
  await setControl(props, '#map', 'magma');
  assert.equal(propRenders.length, n);
  fieldray('color', 'props.exr', '--set', 'color.map="magma"', '-o', 'reference-magma.png');
  figures.propertiesMaxDifference = maxDifference(await canvasRgb(props), readRgb(path.join(outDir, 'reference-magma.png')));
  assert.ok(figures.propertiesMaxDifference <= 1);
  assert.equal(await stopViewer(viewer), 0);
  viewer = null;

  // 8. Attributes (docs/design.md §1b): an attribute can drive the hue, re-mapped on the GPU
  // from the frame's own attribute channels, equal to `fieldray color`. The smoke scene with
  // its density grid read again as an attribute, "temperature", scaled by nothing.
  const smokeScene = JSON.parse(fs.readFileSync(path.join(sourceDir, 'scenes/smoke.json'), 'utf8'));
  smokeScene.field.file = path.resolve(sourceDir, 'scenes', smokeScene.field.file);
  smokeScene.field.attributes = { temperature: { grid: 'density' } };
  smokeScene.image = { width: 192, height: 192 };
  delete smokeScene.output;
  fs.writeFileSync(path.join(outDir, 'attributes.json'), JSON.stringify(smokeScene));
  viewer = await startViewer(path.join(outDir, 'attributes.json'));
  const fire = await browser.newPage();
  const fireRenders = [];
  fire.on('request', (r) => { if (r.url().endsWith('/api/render')) fireRenders.push(1); });
  await fire.goto(viewer.page);
  await fire.evaluate(() => window.fieldrayViewer.ready);
  await settle(fire);
  const options = await fire.evaluate(() => [...document.querySelectorAll('#channel-hue .source option')].map((o) => o.value));
  assert.ok(options.includes('temperature.peak') && options.includes('temperature.mean'), options.join());
  const fireScene = await clickDownload(fire, '#save-json', 'fire-scene.json');
  fieldray('render', fireScene, '-q', '-o', 'fire.exr');
  const m = fireRenders.length;
  await setControl(fire, '#channel-hue .source', 'temperature.peak');
  assert.equal(fireRenders.length, m, 'choosing an attribute made a render request');
  fieldray('color', 'fire.exr', '--set', 'color.hue={"property":"temperature.peak"}', '-o', 'reference-fire.png');
  figures.attributeMaxDifference = maxDifference(await canvasRgb(fire), readRgb(path.join(outDir, 'reference-fire.png')));
  assert.ok(figures.attributeMaxDifference <= 1, `attribute hue vs fieldray color: ${figures.attributeMaxDifference}/255`);
  assert.equal(await stopViewer(viewer), 0);
  viewer = null;
} finally {
  await browser.close();
  if (viewer) viewer.child.kill('SIGKILL');
}
fs.writeFileSync(path.join(outDir, 'figures.json'), JSON.stringify(figures, null, 2) + '\n');
log(JSON.stringify(figures));
log('passed');
