// The integrator on hand-made segments, against the closed forms of docs/design.md §1.
#include <gtest/gtest.h>

#include <cmath>

#include "fieldray/math/normalization.h"
#include "fieldray/model/integrator.h"

namespace fieldray {
namespace {

TEST(PowerFunction, IntegerAndHalfIntegerFastPathsMatchPow) {
  for (double e : {1.0, 2.0, 6.0, 11.0, 0.5, 1.5, 2.5, 10.5, 0.3, 1.7})
    for (double x : {0.0, 1e-300, 0.1, 0.5, 0.99, 1.0}) {
      const double want = std::pow(x, e);
      EXPECT_NEAR(PowerFunction(e)(x), want, 2e-15 * want + 1e-300) << e << " " << x;
    }
}

TEST(Integrator, ConstantDensityClosedForm) {
  const double tau = 2, gamma = 5, c = 0.7, t0 = 0.3, t1 = 1.45;
  PropertyIntegrator in(tau, gamma, false);
  in.reset();
  in.begin(t0, c);
  for (int k = 1; k <= 7; ++k) in.extend(t0 + (t1 - t0) * k / 7, c);
  const PropertySet p = in.finish();
  const double L = t1 - t0, lambda = std::pow(c, gamma) * L;
  EXPECT_NEAR(p.Lambda, lambda, 1e-14);
  EXPECT_NEAR(p.A, 1 - std::exp(-tau * lambda), 1e-14);
  EXPECT_NEAR(p.I, (1 - std::exp(-tau * lambda)) / tau, 1e-14);
  EXPECT_NEAR(p.C, 0.5 * (t0 + t1), 1e-14);
  EXPECT_EQ(p.M, c);
  EXPECT_EQ(p.D, t0);  // first occurrence of the plateau
}

TEST(Integrator, LinearRampIsExactForAnySegmentCount) {
  // ρ(t) = t / L on [0, L]: Λ = L/(γ+1), C = 2L/3, M = 1 at D = L.
  const double L = 1.3, gamma = 3.5, tau = 1.7;
  for (int n : {1, 2, 5, 64}) {
    PropertyIntegrator in(tau, gamma, false);
    in.reset();
    in.begin(0, 0);
    for (int k = 1; k <= n; ++k) in.extend(L * k / n, double(k) / n);
    const PropertySet p = in.finish();
    EXPECT_NEAR(p.Lambda, L / (gamma + 1), 1e-13) << n;
    EXPECT_NEAR(p.C, 2 * L / 3, 1e-13) << n;
    EXPECT_EQ(p.M, 1);
    EXPECT_NEAR(p.D, L, 1e-15);
    EXPECT_NEAR(p.I, p.A / tau, 1e-15);
  }
}

TEST(Integrator, NearlyConstantSegmentIsStable) {
  const double gamma = 10, a = 0.5, b = 0.5 + 1e-9;
  PropertyIntegrator in(1, gamma, false);
  in.reset();
  in.begin(0, a);
  in.extend(2, b);
  // ∫ over [0, 2] of a linear ρ: 2 (b^11 − a^11) / (11 (b − a)) ≈ 2 a^10
  EXPECT_NEAR(in.finish().Lambda, 2 * std::pow(0.5 + 0.5e-9, gamma), 1e-12);
}

TEST(Integrator, DisjointRunsIntegrateOverTheirUnion) {
  // ρ = 1 on [1, 2] and ρ = 0.5 on [4, 6]; nothing in between.
  const double tau = 0.8, gamma = 2;
  PropertyIntegrator in(tau, gamma, false);
  in.reset();
  in.begin(1, 1);
  in.extend(2, 1);
  in.endRun();
  in.begin(4, 0.5);
  in.extend(6, 0.5);
  const PropertySet p = in.finish();
  const double lambda = 1 * 1 + 0.25 * 2;
  EXPECT_NEAR(p.Lambda, lambda, 1e-14);
  // C = (∫ t ρ) / (∫ ρ) = (1.5·1 + 5·0.5·2) / (1 + 1)
  EXPECT_NEAR(p.C, (1.5 + 5.0) / 2.0, 1e-14);
  EXPECT_EQ(p.M, 1);
  EXPECT_EQ(p.D, 1);
}

TEST(Integrator, PeakIsFirstOccurrenceOfTheMaximum) {
  PropertyIntegrator in(1, 1, false);
  in.reset();
  in.begin(0, 0.2);
  in.extend(1, 0.9);
  in.extend(2, 0.4);
  in.extend(3, 0.9);
  const PropertySet p = in.finish();
  EXPECT_EQ(p.M, 0.9);
  EXPECT_EQ(p.D, 1);
}

TEST(Integrator, ConstantPhaseScalesIntensity) {
  // j ≡ k gives I = k (1 − e^(−τΛ)) / τ for any density profile.
  const double tau = 3, gamma = 2, k = 0.6;
  PropertyIntegrator in(tau, gamma, true);
  in.reset();
  in.begin(0, 0.1, k);
  for (int i = 1; i <= 200; ++i)
    in.extend(i * 0.01, 0.1 + 0.8 * std::sin(i * 0.05) * std::sin(i * 0.05), k);
  const PropertySet p = in.finish();
  EXPECT_NEAR(p.I, k * p.A / tau, 1e-12);
}

TEST(Integrator, PhaseIntensityConvergesToTheIntegral) {
  // ρ = 1 on [0, 1], j(t) = t: I = ∫ e^(−τt) t dt = (1 − e^(−τ)(1 + τ)) / τ².
  const double tau = 2;
  PropertyIntegrator in(tau, 1, true);
  in.reset();
  in.begin(0, 1, 0);
  const int n = 2000;
  for (int i = 1; i <= n; ++i) in.extend(double(i) / n, 1, double(i) / n);
  EXPECT_NEAR(in.finish().I, (1 - std::exp(-tau) * (1 + tau)) / (tau * tau), 1e-6);
}

TEST(Integrator, EmptyRayIsAllZero) {
  PropertyIntegrator in(1, 1, false);
  in.reset();
  const PropertySet p = in.finish();
  EXPECT_EQ(p.M, 0);
  EXPECT_EQ(p.D, 0);
  EXPECT_EQ(p.A, 0);
  EXPECT_EQ(p.I, 0);
  EXPECT_EQ(p.C, 0);
}

TEST(Normalize, ClampsAndMapsNonFinite) {
  EXPECT_EQ(normalizeDensity(5, 0, 0.1), 0.5);
  EXPECT_EQ(normalizeDensity(-1, 0, 0.1), 0);
  EXPECT_EQ(normalizeDensity(20, 0, 0.1), 1);
  EXPECT_EQ(normalizeDensity(NAN, 0, 0.1), 0);
  EXPECT_EQ(normalizeDensity(INFINITY, 0, 0.1), 1);
  EXPECT_EQ(normalizeDensity(-INFINITY, 0, 0.1), 0);
}

}  // namespace
}  // namespace fieldray
