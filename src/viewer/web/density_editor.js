// The data editor of `fieldray view` (docs/design.md §11): the field's value histogram
// (GET /api/info's `histogram`, the field sampled on a lattice, drawn log-scaled), with the
// density mapping over it: the range [lo, hi] as two handles, or the piecewise-linear transfer
// function ρ(v) as knots (press on empty space to add one, drag to move, double-click to
// remove; values stay strictly increasing, ρ in [0, 1]). The result is `field.range` or
// `field.transfer` of the render request's patch: it re-traces, as those keys do.
'use strict';
window.FieldrayDensityEditor = (function () {
  const HANDLE_PX = 8;  // how near the pointer must be to pick a handle or a knot

  /// editor(canvas, info, onChange): info is /api/info; onChange() after every edit.
  function create(canvas, info, onChange) {
    const h = info.histogram;
    const state = {
      mode: info.transfer ? 'transfer' : 'range',
      range: (info.range || [h.lo, h.hi]).slice(),
      knots: info.transfer ? info.transfer.map((k) => k.slice())
                           : [[h.lo, 0], [h.hi, 1]],
      touched: false,
    };
    const initial = structuredClone(state);
    // The axis: the data's range, widened to hold the range and the knots as first given.
    let axisLo = Math.min(h.lo, state.range[0], state.knots[0][0]);
    let axisHi = Math.max(h.hi, state.range[1], state.knots[state.knots.length - 1][0]);
    if (!(axisHi > axisLo)) axisHi = axisLo + 1;
    const g = canvas.getContext('2d');
    const pad = 6, axisPx = 16;  // the value axis's labels below the plot
    const bottom = () => canvas.height - axisPx;  // ρ = 0 and the bars' feet
    const xOf = (v) => pad + (v - axisLo) / (axisHi - axisLo) * (canvas.width - 2 * pad);
    const vOf = (x) => axisLo + (x - pad) / (canvas.width - 2 * pad) * (axisHi - axisLo);
    const yOf = (rho) => bottom() - rho * (bottom() - pad);
    const rhoOf = (y) => Math.min(1, Math.max(0, (bottom() - y) / (bottom() - pad)));
    const clampV = (v) => Math.min(axisHi, Math.max(axisLo, v));
    const gap = () => (axisHi - axisLo) * 1e-4;  // knots stay this far apart

    function draw() {
      const w = canvas.width, ht = canvas.height;
      g.clearRect(0, 0, w, ht);
      g.fillStyle = '#111317';
      g.fillRect(0, 0, w, ht);
      // Bars, log-scaled so that a background of zeros leaves the rest visible.
      const top = Math.log1p(Math.max(...h.counts, 1));
      const bin = (h.hi - h.lo) / h.counts.length;
      g.fillStyle = '#59636f';
      h.counts.forEach((c, i) => {
        if (!c) return;
        const x0 = xOf(h.lo + i * bin), x1 = xOf(h.lo + (i + 1) * bin);
        const bar = Math.log1p(c) / top * (bottom() - pad);
        g.fillRect(x0, bottom() - bar, Math.max(1, x1 - x0 - 0.5), bar);
      });
      // The value axis, in the field's units, with the legend's round ticks.
      const C = window.FieldrayColour;
      g.fillStyle = '#b9c2cf';
      g.font = '10px system-ui, sans-serif';
      g.textAlign = 'center';
      for (const v of C.niceTicks(axisLo, axisHi, 4, false)) {
        const x = xOf(v), label = C.tickLabel(v), half = g.measureText(label).width / 2 + 1;
        g.fillRect(x, bottom(), 1, 3);
        g.fillText(label, Math.min(w - half, Math.max(half, x)), ht - 3);
      }
      g.strokeStyle = '#ffb74d';
      g.fillStyle = '#ffb74d';
      g.lineWidth = 2;
      if (state.mode === 'range') {
        // Outside the range the density is clamped: shade it; the ramp ρ rises across it.
        const [lo, hi] = state.range;
        g.fillStyle = 'rgba(0, 0, 0, 0.45)';
        g.fillRect(0, 0, xOf(lo), bottom());
        g.fillRect(xOf(hi), 0, w - xOf(hi), bottom());
        g.beginPath();
        g.moveTo(0, yOf(0)); g.lineTo(xOf(lo), yOf(0)); g.lineTo(xOf(hi), yOf(1)); g.lineTo(w, yOf(1));
        g.stroke();
        g.fillStyle = '#ffb74d';
        for (const v of state.range) g.fillRect(xOf(v) - 2, 0, 4, bottom());
      } else {
        g.beginPath();
        state.knots.forEach(([v, rho], i) => (i ? g.lineTo(xOf(v), yOf(rho)) : g.moveTo(xOf(v), yOf(rho))));
        g.stroke();
        for (const [v, rho] of state.knots) {
          g.beginPath();
          g.arc(xOf(v), yOf(rho), 4, 0, 2 * Math.PI);
          g.fill();
        }
      }
    }

    function pointer(e) {
      const r = canvas.getBoundingClientRect();
      return [(e.clientX - r.left) * canvas.width / r.width, (e.clientY - r.top) * canvas.height / r.height];
    }
    function nearestKnot(x, y) {
      let best = -1, bestD = HANDLE_PX;
      state.knots.forEach(([v, rho], i) => {
        const d = Math.hypot(xOf(v) - x, yOf(rho) - y);
        if (d <= bestD) { best = i; bestD = d; }
      });
      return best;
    }
    let drag = null;  // { kind: 'range', end } or { kind: 'knot', index }
    function changed() { state.touched = true; draw(); onChange(); }
    function moveTo(x, y) {
      if (!drag) return;
      const v = clampV(vOf(x));
      if (drag.kind === 'range') {
        const r = state.range;
        if (drag.end === 0) r[0] = Math.min(v, r[1] - gap()); else r[1] = Math.max(v, r[0] + gap());
      } else {
        const k = state.knots, i = drag.index;
        const lo = i > 0 ? k[i - 1][0] + gap() : axisLo, hi = i < k.length - 1 ? k[i + 1][0] - gap() : axisHi;
        k[i] = [Math.min(hi, Math.max(lo, v)), rhoOf(y)];
      }
      changed();
    }
    canvas.addEventListener('pointerdown', (e) => {
      const [x, y] = pointer(e);
      if (state.mode === 'range') {
        const d = state.range.map((v) => Math.abs(xOf(v) - x));
        drag = { kind: 'range', end: d[0] <= d[1] ? 0 : 1 };  // the nearer handle jumps here
      } else {
        let i = nearestKnot(x, y);
        if (i < 0) {  // a new knot, in value order (not onto an existing value)
          const v = clampV(vOf(x));
          if (state.knots.some(([kv]) => Math.abs(kv - v) < gap())) return;
          i = state.knots.findIndex(([kv]) => kv > v);
          if (i < 0) i = state.knots.length;
          state.knots.splice(i, 0, [v, rhoOf(y)]);
        }
        drag = { kind: 'knot', index: i };
      }
      canvas.setPointerCapture(e.pointerId);
      moveTo(x, y);
    });
    canvas.addEventListener('pointermove', (e) => { if (drag) moveTo(...pointer(e)); });
    const end = () => { drag = null; };
    canvas.addEventListener('pointerup', end);
    canvas.addEventListener('pointercancel', end);
    canvas.addEventListener('dblclick', (e) => {
      if (state.mode !== 'transfer' || state.knots.length <= 2) return;
      const i = nearestKnot(...pointer(e));
      if (i >= 0) { state.knots.splice(i, 1); changed(); }
    });

    draw();
    return {
      state: () => structuredClone(state),
      setMode(mode) { state.mode = mode; changed(); },
      setRange(lo, hi) {
        if (!(hi > lo)) return false;
        state.range = [lo, hi];
        axisLo = Math.min(axisLo, lo); axisHi = Math.max(axisHi, hi);
        changed();
        return true;
      },
      reset() { Object.assign(state, structuredClone(initial)); state.touched = true; draw(); onChange(); },
      /// The patch's field keys: none until the user edits, then exactly one of the two.
      fieldPatch() {
        if (!state.touched) return null;
        return state.mode === 'range' ? { range: state.range.slice(), transfer: null }
                                      : { transfer: state.knots.map((k) => k.slice()), range: null };
      },
    };
  }
  return { create };
})();
