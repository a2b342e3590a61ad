// The sampling lattice shared by every sampled field: along one interval of S that starts at
// t0, samples sit at t0 + k·h (computed, not accumulated, so the lattice is the same whether
// or not empty space was skipped), plus the ends of every span marched. The sink is the
// PropertyIntegrator or any type with begin/extend/inRun/lastT (threshold search, …).
#pragma once

#include <cmath>
#include <vector>

#include "fieldray/field/field.h"
#include "fieldray/math/geometry.h"
#include "fieldray/model/integrator.h"

namespace fieldray {

/// Feeds `integrator` the samples of span [a, b] ⊂ interval (t0 = start of the interval,
/// lattice step h). `density(t, j)` returns ρ at t and sets the phase value j.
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
  for (double k = std::floor((a - t0) / h) + 1;; k += 1) {
    const double t = t0 + k * h;
    if (t >= b || integrator.done()) break;
    if (t <= integrator.lastT()) continue;
    const double rho = density(t, j);
    integrator.extend(t, rho, j);
  }
  if (b > integrator.lastT()) {
    const double rho = density(b, j);
    integrator.extend(b, rho, j);
  }
}

/// The emitter model over every interval of S: traversal by the field, integration by
/// `integrator`, on the lattice of step h (world units); or, for a field with exact cells,
/// the field's own exact path (field.h). Dispatched per tile on the concrete field type.
template <bool kPhase, class FieldT, class PhaseT>
void integrateEmitter(const FieldT& field, const WorldRay& ray,
                      const std::vector<RayInterval>& intervals,
                      typename FieldT::ThreadState& state, double h, const Normalization& norm,
                      const PhaseT& phase, PropertyIntegrator& integrator) {
  if constexpr (FieldT::kSegmentPath == SegmentPath::ExactCells) {
    field.template integrateExact<kPhase>(ray, intervals, state, norm, phase, integrator);
  } else {
    const auto sampler = field.raySampler(ray);
    auto density = [&](double t, double& j) {
      if constexpr (kPhase) {
        Vec3d g;
        const double v = sampler.value(t, g);
        j = phase(g * norm.invSpan);
        return norm.density(v);
      } else {
        return norm.density(sampler.value(t));
      }
    };
    for (const RayInterval& iv : intervals) {
      field.forEachSpan(sampler, iv, state, [&](double a, double b) {
        marchSpan(iv.t0, h, a, b, density, integrator);
      });
      integrator.endRun();
    }
  }
}

}  // namespace fieldray
