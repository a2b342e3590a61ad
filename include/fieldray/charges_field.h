// The paper's Figure 6 field: the electrostatic potential v(x) = Σ q_i / |x − p_i| of point
// charges, evaluated analytically at every sample (no grid), inside a box. Positions are kept
// in the fitted world, with charges rescaled so v keeps the units of the scene.
#pragma once

#include <vector>

#include "fieldray/phase_function.h"
#include "fieldray/ray_march.h"
#include "fieldray/boundary_scene.h"

namespace fieldray {

class ChargesField {
 public:
  struct Charge {
    Vec3d position;  // fitted world
    double charge;   // q / (fitted-world length unit)
  };
  std::vector<Charge> charges;
  Vec3d boxMin, boxMax;  ///< fitted world
  double lo = 0, invSpan = 1;
  double step = 1;  ///< world units

  double potential(const Vec3d& x) const {
    double v = 0;
    for (const Charge& c : charges) v += c.charge / (x - c.position).length();
    return v;
  }
  double potential(const Vec3d& x, Vec3d& gradient) const {
    double v = 0;
    gradient = Vec3d(0, 0, 0);
    for (const Charge& c : charges) {
      const Vec3d r = x - c.position;
      const double inv = 1 / r.length();
      v += c.charge * inv;
      gradient -= r * (c.charge * inv * inv * inv);
    }
    return v;
  }

  TriangleMesh extentMesh() const { return boxMesh(boxMin, boxMax); }

  struct ThreadState {};
  ThreadState threadState() const { return {}; }

  template <bool kPhase>
  void integrate(const WorldRay& ray, const std::vector<RayInterval>& intervals, ThreadState&,
                 const PhaseFunction& phase, PropertyIntegrator& integrator) const {
    auto density = [&](double t, double& j) {
      const Vec3d x = ray(t);
      if constexpr (kPhase) {
        Vec3d g;
        const double v = potential(x, g);
        j = phase(g * invSpan);
        return normalizeDensity(v, lo, invSpan);
      } else {
        return normalizeDensity(potential(x), lo, invSpan);
      }
    };
    for (const RayInterval& iv : intervals) {
      marchSpan(iv.t0, step, iv.t0, iv.t1, density, integrator);
      integrator.endRun();
    }
  }
};

}  // namespace fieldray
