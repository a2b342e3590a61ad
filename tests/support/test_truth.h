// Closed forms the render tests compare against (docs/design.md §1): chords through boxes and the
// properties of a ray through a linear field.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "fieldray/io/image/property_image.h"
#include "fieldray/model/integrator.h"
#include "fieldray/scene/scene_desc.h"
#include "fieldray/trace/camera.h"

namespace fieldray::test {

/// Entry and exit of a ray through an axis-aligned box (slab method).
inline bool chord(const Vec3d& o, const Vec3d& d, const Vec3d& lo, const Vec3d& hi, double& t0,
                  double& t1) {
  t0 = 0;
  t1 = 1e300;
  for (int a = 0; a < 3; ++a) {
    const double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  return t1 > t0;
}

struct LinearField {
  Vec3d g{0.3, 0.2, -0.1};
  double v0 = 1;
  double operator()(const Vec3d& p) const { return v0 + g.dot(p); }
};

/// Closed-form properties of a ray through a box holding a linear field, ρ = (v − lo)/(hi − lo).
inline PropertySet linearTruth(const LinearField& f, double lo, double hi, const Vec3d& o,
                               const Vec3d& d, double t0, double t1, double tau, double gamma) {
  const double a = (f(o) - lo) / (hi - lo), b = f.g.dot(d) / (hi - lo);  // ρ(t) = a + b t
  PropertySet p;
  const double r0 = a + b * t0, r1 = a + b * t1;
  p.Lambda = (std::pow(r1, gamma + 1) - std::pow(r0, gamma + 1)) / ((gamma + 1) * b);
  p.A = 1 - std::exp(-tau * p.Lambda);
  p.I = p.A / tau;
  const double rhoInt = a * (t1 - t0) + b * (t1 * t1 - t0 * t0) / 2;
  const double tRhoInt = a * (t1 * t1 - t0 * t0) / 2 + b * (t1 * t1 * t1 - t0 * t0 * t0) / 3;
  p.C = tRhoInt / rhoInt;
  p.M = std::max(r0, r1);
  p.D = r0 >= r1 ? t0 : t1;
  return p;
}

/// Closed-form properties of a density that is piecewise linear along the ray through the
/// points (t_i, ρ_i), t increasing: each piece is integrated exactly.
inline PropertySet piecewiseLinearTruth(const std::vector<std::pair<double, double>>& points,
                                        double tau, double gamma) {
  PropertySet p;
  for (const auto& [t, rho] : points)
    if (rho > p.M) p.M = rho, p.D = t;
  double rhoInt = 0, tRhoInt = 0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const auto [t0, r0] = points[i];
    const auto [t1, r1] = points[i + 1];
    const double b = (r1 - r0) / (t1 - t0), a = r0 - b * t0;
    // ∫ρ^γ = L (r1^(γ+1) − r0^(γ+1)) / ((γ+1)(r1 − r0)); for r1 ≈ r0 that cancels, and the
    // mean value form is exact to rounding instead.
    p.Lambda += std::abs(r1 - r0) > 1e-6 * (r0 + r1)
                    ? (std::pow(r1, gamma + 1) - std::pow(r0, gamma + 1)) / ((gamma + 1) * b)
                    : (t1 - t0) * std::pow(0.5 * (r0 + r1), gamma);
    rhoInt += a * (t1 - t0) + b * (t1 * t1 - t0 * t0) / 2;
    tRhoInt += a * (t1 * t1 - t0 * t0) / 2 + b * (t1 * t1 * t1 - t0 * t0 * t0) / 3;
  }
  p.A = 1 - std::exp(-tau * p.Lambda);
  p.I = p.A / tau;
  p.C = rhoInt > 0 ? tRhoInt / rhoInt : 0;
  return p;
}

/// Compares every pixel of a render of a linear field inside the box [boxLo, boxHi] with the
/// closed forms (pixels whose ray misses the box must be empty); returns the pixels checked.
/// `absTol` bounds A, I and M, `relTol` the relative error of C and D.
inline int expectImageMatchesLinearTruth(const PropertyImage& img, const Camera& camera,
                                         const Vec3d& boxLo, const Vec3d& boxHi,
                                         const LinearField& field, double lo, double hi, double tau,
                                         double gamma, double absTol, double relTol,
                                         const std::string& what) {
  int checked = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const WorldRay ray = camera.pixelRay(x, y);
      double t0, t1;
      const std::size_t i = std::size_t(y) * img.width + x;
      if (!chord(ray.eye(), ray.dir(), boxLo, boxHi, t0, t1)) {
        EXPECT_EQ(img.A[i], 0) << what;
        continue;
      }
      const PropertySet want = linearTruth(field, lo, hi, ray.eye(), ray.dir(), t0, t1, tau, gamma);
      EXPECT_NEAR(img.A[i], want.A, absTol) << what << " " << x << "," << y;
      EXPECT_NEAR(img.I[i], want.I, absTol) << what << " " << x << "," << y;
      EXPECT_NEAR(img.C[i], want.C, relTol * want.C) << what << " " << x << "," << y;
      EXPECT_NEAR(img.D[i], want.D, relTol * want.D) << what << " " << x << "," << y;
      EXPECT_NEAR(img.M[i], want.M, absTol) << what << " " << x << "," << y;
      ++checked;
    }
  return checked;
}

}  // namespace fieldray::test
