// The sampling lattice shared by every sampled field: along one interval of S that starts at
// t0, samples sit at t0 + k·h (computed, not accumulated, so the lattice is the same whether
// or not empty space was skipped), plus the ends of every span marched. The sink is the
// PropertyIntegrator or any type with begin/extend/inRun/lastT (threshold search, …).
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>
#include <vector>

#include "fieldray/field/field.h"
#include "fieldray/math/geometry.h"
#include "fieldray/model/integrator.h"

namespace fieldray {

/// Whether a density function also evaluates a block of n parameters at once:
/// `values(const double* t, int n, double* out)` (BlockValues below, for samplers that can).
template <class Fn, class = void>
struct HasBlockValues : std::false_type {};
template <class Fn>
struct HasBlockValues<Fn,
                      std::void_t<decltype(std::declval<const Fn&>().values(
                          static_cast<const double*>(nullptr), 0, static_cast<double*>(nullptr)))>>
    : std::true_type {};

/// Feeds `integrator` the samples of span [a, b] ⊂ interval (t0 = start of the interval,
/// lattice step h). `density(t, j)` returns the sample at t (ρ, or the raw value for a
/// BendSplitter) and sets the phase value j. A density function with block values (which
/// leave j = 1) is evaluated kBlock lattice points at a time before they are integrated: one
/// sample at a time, each sample's square roots and divisions wait on the previous sample's
/// integration; in a block they overlap, and the sampler's loop vectorises (two-charges.json,
/// README "Performance"). The samples and their order are the same either way.
template <class DensityFn, class Sink = PropertyIntegrator>
inline void marchSpan(double t0, double h, double a, double b, const DensityFn& density,
                      Sink& integrator) {
  double j = 1;
  if (!integrator.inRun()) {
    const double rho = density(a, j);
    integrator.begin(a, rho, j);
  } else if (a > integrator.lastT()) {
    const double rho = density(a, j);
    integrator.extend(a, rho, j);
  }
  double k = std::floor((a - t0) / h) + 1;
  if constexpr (HasBlockValues<DensityFn>::value) {
    constexpr int kBlock = 16;
    double ts[kBlock], values[kBlock];
    for (bool more = true; more && !integrator.done();) {
      int n = 0;
      for (; n < kBlock; ++n, k += 1) {
        ts[n] = t0 + k * h;
        if (ts[n] >= b) {
          more = false;
          break;
        }
      }
      density.values(ts, n, values);
      for (int i = 0; i < n && !integrator.done(); ++i)
        if (ts[i] > integrator.lastT()) integrator.extend(ts[i], values[i], 1.0);
    }
  } else {
    for (;; k += 1) {
      const double t = t0 + k * h;
      if (t >= b || integrator.done()) break;
      if (t <= integrator.lastT()) continue;
      const double rho = density(t, j);
      integrator.extend(t, rho, j);
    }
  }
  if (b > integrator.lastT()) {
    const double rho = density(b, j);
    integrator.extend(b, rho, j);
  }
}

/// The raw field value along one ray for marchSpan, from a sampler that also reads a block
/// of parameters at once (`values`, ChargesField); phase values stay 1.
template <class Sampler>
struct BlockValues {
  const Sampler& sampler;
  double operator()(double t, double&) const { return sampler.value(t); }
  void values(const double* t, int n, double* out) const { sampler.values(t, n, out); }
};

/// Between the samples of a lattice march the field is taken to be linear in t, so ρ(v(t))
/// bends where v crosses a bend of the density map (normalization.h): this sink takes raw
/// values, inserts a sample at every such crossing and hands densities on, so that ρ is
/// linear on every piece the integrator sees (exact on linear data; docs/design.md §1).
template <class DensityMap, class Sink>
class BendSplitter {
 public:
  BendSplitter(const DensityMap& norm, Sink& sink) : norm_(norm), sink_(sink) {}
  bool inRun() const { return sink_.inRun(); }
  double lastT() const { return sink_.lastT(); }
  bool done() const { return sink_.done(); }
  void begin(double t, double v, double j) {
    t_ = t, v_ = v, j_ = j, piece_ = norm_.piece(v);
    sink_.begin(t, norm_.density(v), j);
  }
  [[gnu::always_inline]] void extend(double t, double v, double j) {
    const int piece = norm_.piece(v);
    if (__builtin_expect(piece != piece_, 0)) splitAtBends(t, v, j);  // rare: a knot crossed
    t_ = t, v_ = v, j_ = j, piece_ = piece;
    sink_.extend(t, norm_.density(v), j);
  }

 private:
  // Out of line, so that the common path keeps the one inlined call of the sink's extend;
  // with the one-comparison piece() test this keeps the march within 3% of no splitting.
  [[gnu::noinline]] void splitAtBends(double t, double v, double j) {
    norm_.forEachBend(v_, v, [&](double u) {
      const double f = (u - v_) / (v - v_);
      sink_.extend(t_ + f * (t - t_), norm_.density(u), j_ + f * (j - j_));
    });
  }

  DensityMap norm_;
  Sink& sink_;
  double t_ = 0, v_ = 0, j_ = 1;
  int piece_ = 0;
};

/// The emitter model over every interval of S: traversal by the field, integration by
/// `integrator`, on the lattice of step h (world units); or, for a field with exact cells,
/// the field's own exact path (field.h). Dispatched per tile on the concrete field type.
/// Whether a lattice field skips empty space with HDDA spans (whose ends are samples too).
template <class FieldT, class = void>
struct HasActiveSpans : std::false_type {};
template <class FieldT>
struct HasActiveSpans<FieldT, std::void_t<decltype(std::declval<const FieldT&>().activeSpans)>>
    : std::true_type {};
template <class FieldT>
bool marchesActiveSpans(const FieldT& field) {
  if constexpr (HasActiveSpans<FieldT>::value)
    return field.activeSpans != nullptr;
  else
    return false;
}

/// The emitter over every interval of S. With a `window` [wa, wb) (one rank's owned stretch
/// of the ray, owned_segments.h) a lattice field without HDDA spans is marched only between
/// the lattice points around it: those points are samples of the whole march too, so the
/// samples in the window, and the owned segments, are the single process's exactly.
template <bool kPhase, class FieldT, class PhaseT, class Sink = PropertyIntegrator>
void integrateEmitter(const FieldT& field, const WorldRay& ray,
                      const std::vector<RayInterval>& intervals,
                      typename FieldT::ThreadState& state, double h, const Normalization& norm,
                      const PhaseT& phase, Sink& integrator, double wa = -HUGE_VAL,
                      double wb = HUGE_VAL) {
  if constexpr (FieldT::kSegmentPath == SegmentPath::ExactCells) {
    field.template integrateExact<kPhase>(ray, intervals, state, norm, phase, integrator);
  } else {
    const auto sampler = field.raySampler(ray);
    using Sampler = std::decay_t<decltype(sampler)>;
    norm.visit([&](const auto& map) {
      auto oneValue = [&](double t, double& j) __attribute__((always_inline)) {
        if constexpr (kPhase) {
          Vec3d g;
          const double v = sampler.value(t, g);
          j = phase(g * map.slope(v));
          return v;
        } else {
          return sampler.value(t);
        }
      };
      const auto value = [&] {  // without a phase function, a block at a time where it can
        if constexpr (!kPhase && HasBlockValues<Sampler>::value)
          return BlockValues<Sampler>{sampler};
        else
          return oneValue;
      }();
      BendSplitter<std::decay_t<decltype(map)>, Sink> splitter(map, integrator);
      const bool windowed = (wa > -HUGE_VAL || wb < HUGE_VAL) && !marchesActiveSpans(field);
      for (const RayInterval& iv : intervals) {
        double lo = -HUGE_VAL, hi = HUGE_VAL;
        if (windowed) {
          if (!(wb > iv.t0 && wa <= iv.t1)) continue;  // no owned segment starts here
          lo = std::max(iv.t0, iv.t0 + std::floor((wa - iv.t0) / h) * h);
          hi = std::min(iv.t1, iv.t0 + std::ceil((wb - iv.t0) / h) * h);
        }
        field.forEachSpan(sampler, iv, state, [&](double a, double b) {
          a = std::max(a, lo), b = std::min(b, hi);
          if (a <= b) marchSpan(iv.t0, h, a, b, value, splitter);
        });
        integrator.endRun();
      }
    });
  }
}

}  // namespace fieldray
