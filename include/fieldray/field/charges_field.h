// The paper's Figure 6 field: the electrostatic potential v(x) = Σ q_i / |x − p_i| of point
// charges, evaluated analytically at every sample (no grid), inside a box. Positions are kept
// in the fitted world, with charges rescaled so v keeps the units of the scene. The same
// traversal interface as GridField (RaySampler, forEachSpan), without empty-space skipping.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "fieldray/field/field.h"
#include "fieldray/field/ray_march.h"
#include "fieldray/math/geometry.h"

namespace fieldray {

class ChargesField {
 public:
  struct Charge {
    Vec3d position;  // fitted world
    double charge;   // q / (fitted-world length unit)
  };
  std::vector<Charge> charges;
  Vec3d boxMin, boxMax;   ///< fitted world
  ValueRange valueRange;  ///< of the potential over the box: the default normalisation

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

  /// The world step of the sampling lattice: `fraction` of the box's longest side / 256.
  double latticeStep(double fraction) const {
    const Vec3d size = boxMax - boxMin;
    return fraction * std::max({size.x(), size.y(), size.z()}) / 256;
  }
  static constexpr SegmentPath kSegmentPath = SegmentPath::Lattice;

  TriangleMesh extentMesh() const { return boxMesh(boxMin, boxMax); }

  struct ThreadState {};
  ThreadState threadState() const { return {}; }

  /// Reads the potential along one ray (see GridField::RaySampler).
  class RaySampler {
   public:
    RaySampler(const ChargesField& f, const WorldRay& ray) : field_(&f), ray_(ray) {}
    double value(double t) const { return field_->potential(ray_(t)); }
    /// value() at n parameters at once, to the bit (the same operations in the same order),
    /// written over plain doubles so that the compiler vectorises the square roots and
    /// divisions across samples (ray_march.h, "blocks").
    void values(const double* t, int n, double* out) const {
      const Vec3d o = ray_.eye(), d = ray_.dir();
      for (int k = 0; k < n; ++k) out[k] = 0;
      for (const Charge& c : field_->charges) {
        const Vec3d p = c.position;
        const double q = c.charge;
        for (int k = 0; k < n; ++k) {
          const double x = (o[0] + d[0] * t[k]) - p[0], y = (o[1] + d[1] * t[k]) - p[1],
                       z = (o[2] + d[2] * t[k]) - p[2];
          out[k] += q / std::sqrt(x * x + y * y + z * z);
        }
      }
    }
    double value(double t, Vec3d& worldGradient) const {
      return field_->potential(ray_(t), worldGradient);
    }

   private:
    const ChargesField* field_;
    WorldRay ray_;
  };
  RaySampler raySampler(const WorldRay& ray) const { return RaySampler(*this, ray); }

  template <class MarchFn>
  void forEachSpan(const RaySampler&, const RayInterval& iv, ThreadState&, MarchFn&& march) const {
    march(iv.t0, iv.t1);
  }
};

}  // namespace fieldray
