// The sampling lattice shared by every sampled field: along one interval of S that starts at
// t0, samples sit at t0 + k·h (computed, not accumulated, so the lattice is the same whether
// or not empty space was skipped), plus the ends of every span marched.
#pragma once

#include <cmath>

#include "fieldray/integrator.h"

namespace fieldray {

/// Feeds `integrator` the samples of span [a, b] ⊂ interval (t0 = start of the interval,
/// lattice step h). `density(t, j)` returns ρ at t and sets the phase value j.
template <class DensityFn>
inline void marchSpan(double t0, double h, double a, double b, const DensityFn& density,
                      PropertyIntegrator& integrator) {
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
    if (t >= b) break;
    if (t <= integrator.lastT()) continue;
    const double rho = density(t, j);
    integrator.extend(t, rho, j);
  }
  if (b > integrator.lastT()) {
    const double rho = density(b, j);
    integrator.extend(b, rho, j);
  }
}

}  // namespace fieldray
