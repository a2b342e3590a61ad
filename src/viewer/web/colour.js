// The paper's colour phase on the page (docs/design.md §3, §11), written to match
// src/color/color_map.cpp step for step: the ranges here feed the WebGL shader in viewer.js,
// and the CPU mapping below draws the legend. A colour block is the scene file's own
// (`color`), every key spelled out by the server (view_session.cpp colorJson).
'use strict';
(function () {
  /// The ray properties by name, as /api/info lists them (model/properties.h): label, caption
  /// and unit ("density": ρ, shown in the field's units; "length": fitted, shown in data world
  /// units; "plain").
  let properties = {};
  function useProperties(list) { properties = Object.fromEntries(list.map((p) => [p.name, p])); }
  const unitOf = (property) => (properties[property] || {}).unit;

  /// The covered values (A > 0; positive ones on a log scale) of a property, sorted once per
  /// frame, so a slider that moves a percentile costs two array reads.
  function covered(frame, property, log) {
    const key = property + (log ? ':log' : '');
    frame.sorted = frame.sorted || {};
    if (!frame.sorted[key]) {
      const values = frame.channel[property], a = frame.channel.A;
      const out = [];
      for (let i = 0; i < values.length; ++i)
        if (a[i] > 0 && (!log || values[i] > 0)) out.push(values[i]);
      frame.sorted[key] = Float32Array.from(out).sort();
    }
    return frame.sorted[key];
  }

  /// The min and max of the covered values, by one scan (cached per frame).
  function extremes(frame, property, log) {
    const key = property + (log ? ':log' : '');
    frame.extremes = frame.extremes || {};
    if (!frame.extremes[key]) {
      const values = frame.channel[property], a = frame.channel.A;
      let lo = Infinity, hi = -Infinity;
      for (let i = 0; i < values.length; ++i) {
        const x = values[i];
        if (a[i] > 0 && (!log || x > 0)) { if (x < lo) lo = x; if (x > hi) hi = x; }
      }
      frame.extremes[key] = lo <= hi ? [lo, hi] : null;
    }
    return frame.extremes[key];
  }

  /// resolveChannel of color_map.cpp: constant, fixed, image min–max, or nearest-rank percentiles.
  function resolveRange(ch, frame) {
    if ('constant' in ch) return [ch.constant, ch.constant];
    if (ch.range) return [ch.range[0], ch.range[1]];
    const log = ch.scale === 'log';
    if (!ch.percentile) return extremes(frame, ch.property, log) || (log ? [1, 10] : [0, 1]);
    const v = covered(frame, ch.property, log);
    if (v.length === 0) return log ? [1, 10] : [0, 1];
    const at = (pct) => v[Math.round((pct / 100) * (v.length - 1))];
    return [at(ch.percentile[0]), at(ch.percentile[1])];
  }

  function clamp01(n) { return n > 0 ? (n < 1 ? n : 1) : 0; }

  /// x̂: the value normalised by the channel's range, inverted on request.
  function normalized(ch, r, x) {
    const [lo, hi] = r;
    let n;
    if (ch.scale === 'log') n = hi > lo ? clamp01(x > 0 ? Math.log(x / lo) / Math.log(hi / lo) : 0) : (x >= lo ? 1 : 0);
    else if (hi > lo) n = clamp01((x - lo) / (hi - lo));
    else n = x >= lo ? 1 : 0;
    return shaped(ch, ch.invert ? 1 - n : n);
  }

  /// x̂ through the channel's exponent and `to` range (color_map.h shapedValue).
  function shaped(ch, n) {
    const e = ch.exponent === undefined ? 1 : ch.exponent, to = ch.to || [0, 1];
    return to[0] + (e === 1 ? n : Math.pow(n, e)) * (to[1] - to[0]);
  }

  function hsvToRgb(h, s, v) {
    h = h % 360;
    if (h < 0) h += 360;
    const c = v * s, hp = h / 60, x = c * (1 - Math.abs((hp % 2) - 1)), m = v - c;
    const sector = [[c, x, 0], [x, c, 0], [0, c, x], [0, x, c], [x, 0, c], [c, 0, x]];
    const [r, g, b] = sector[Math.min(Math.floor(hp), 5)];
    return [r + m, g + m, b + m];
  }

  /// A table map's colour at x, faded by s towards its luminance and scaled by v.
  function mapColour(table, x, s, v) {
    const position = clamp01(x) * (table.length - 1);
    const i = Math.min(Math.floor(position), table.length - 2), f = position - i;
    const base = [0, 1, 2].map((c) => table[i][c] + f * (table[i + 1][c] - table[i][c]));
    const grey = 0.2126 * base[0] + 0.7152 * base[1] + 0.0722 * base[2];
    return base.map((b) => v * (grey + s * (b - grey)));
  }

  /// A property's value in the units the legend shows: M in the field's units (unless a
  /// transfer function made it ρ), D and C in data world units; fromUnits is the inverse.
  function toUnits(property, v, units) {
    if (!units) return v;
    const unit = unitOf(property);
    if (unit === 'density' && !units.transfer) return units.fieldLo + v * (units.fieldHi - units.fieldLo);
    if (unit === 'length') return v * units.worldPerFitted;
    return v;
  }
  function fromUnits(property, v, units) {
    if (!units) return v;
    const unit = unitOf(property);
    if (unit === 'density' && !units.transfer)
      return units.fieldHi > units.fieldLo ? (v - units.fieldLo) / (units.fieldHi - units.fieldLo) : 0;
    if (unit === 'length' && units.worldPerFitted > 0) return v / units.worldPerFitted;
    return v;
  }

  /// What the legend explains: the first of hue, value, saturation that a property drives.
  function legendScale(color, ranges, units, table) {
    const roles = [['hue', color.hue], ['value', color.value], ['saturation', color.saturation]];
    const found = roles.find(([, ch]) => !('constant' in ch));
    if (!found) return null;
    const [role, ch] = found;
    const r = ranges[role];
    const log = ch.scale === 'log';
    const valueAt = (f) => {
      const x = ch.invert ? 1 - f : f;
      return log ? r[0] * Math.pow(r[1] / r[0], x) : r[0] + x * (r[1] - r[0]);
    };
    const inUnits = (v) => toUnits(ch.property, v, units);
    // The legend's words (colorize.cpp caption, from the same table).
    const captionOf = (name) => {
      const p = properties[name];
      if (!p) return null;
      const head = `${p.name}: ${p.caption}`;
      if (p.unit === 'density')
        return units.transfer ? `${head} density (transfer function)`
          : `${head} ${units.fieldName || 'value'} (${units.fieldUnits || 'data units'})`;
      return p.unit === 'length' ? `${head} (world units)` : head;
    };
    const constant = (c, fallback) => ('constant' in c ? c.constant : fallback);
    const colourAt = (bar) => {
      const f = shaped(ch, bar);  // the bar runs linearly in the property, as the ticks do
      if (role === 'hue') {
        const s = constant(color.saturation, 1), v = constant(color.value, 1);
        return table ? mapColour(table, f, s, v) : hsvToRgb(color.hue_degrees[0] + (color.hue_degrees[1] - color.hue_degrees[0]) * f, s, v);
      }
      const h = constant(color.hue, color.hue_degrees[1]);
      const s = role === 'saturation' ? 1 - f : constant(color.saturation, 1);
      const v = role === 'value' ? f : constant(color.value, 1);
      return table ? mapColour(table, h / 360, s, v) : hsvToRgb(h, s, v);
    };
    // Round ticks in data units at their bar positions (colorize.cpp niceTicks, the same rule).
    const at = (f) => inUnits(valueAt(f)), v0 = at(0), v1 = at(1);
    const ticks = niceTicks(Math.min(v0, v1), Math.max(v0, v1), 5, log && r[0] > 0).map((v) => {
      let a = 0, b = 1;
      for (let i = 0; i < 60; i++) { const m = 0.5 * (a + b); if ((at(m) < v) === (v1 >= v0)) a = m; else b = m; }
      return [0.5 * (a + b), v];
    }).sort((p, q) => p[0] - q[0]);
    // An attribute's property (name.peak, name.mean) is in the attribute's raw units.
    const caption = captionOf(ch.property) ||
      ch.property + (ch.property.endsWith('.mean') ? ' (light-weighted mean)' : " (at the density's peak)");
    return { role, caption: caption + ' → ' + role, ticks, colourAt };
  }

  /// Round tick values inside [lo, hi] (colorize.h niceTicks).
  function niceTicks(lo, hi, count, logScale) {
    if (!Number.isFinite(lo) || !Number.isFinite(hi)) return [];
    if (!(hi > lo)) return [lo];
    let ticks = [];
    if (logScale && lo > 0 && hi / lo >= 10) {
      for (const fine of [false, true]) {
        ticks = [];
        for (let e = Math.floor(Math.log10(lo)); e <= Math.ceil(Math.log10(hi)); e++)
          for (const m of [1, 2, 5]) {
            const v = m * Math.pow(10, e);
            if ((m === 1 || fine) && v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push(v);
          }
        if (ticks.length >= count) break;
      }
      while (ticks.length > 2 * count) ticks = ticks.filter((_, i) => i % 2 === 0);
      if (ticks.length >= 2) return ticks;
    }
    const e = Math.floor(Math.log10(hi - lo));
    for (let k = 0; k < 12; k++) {
      const step = [5, 2, 1][k % 3] * Math.pow(10, e - Math.floor(k / 3));
      ticks = [];
      for (let i = Math.ceil(lo / step - 1e-9); i * step <= hi + 1e-9 * step; i++) ticks.push(i * step);
      if (ticks.length >= count) break;
    }
    return ticks;
  }

  /// A legend tick's label: three significant digits, in exponent form below 1e-3 and from
  /// 1e4 on, so that labels stay short ("1.01e-5", not "0.0000101", which the bar's end cut).
  function tickLabel(v) {
    const a = Math.abs(v);
    if (!Number.isFinite(v)) return String(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e4)) {
      const [mantissa, exponent] = v.toExponential(2).split('e');
      return `${Number(mantissa)}e${Number(exponent)}`;
    }
    return Number(v.toPrecision(3)).toString();
  }

  window.FieldrayColour = { useProperties, covered, resolveRange, normalized, shaped, hsvToRgb, mapColour, legendScale,
                            tickLabel, niceTicks, toUnits, fromUnits };
})();
