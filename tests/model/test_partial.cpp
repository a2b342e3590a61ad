// Ray parts and their front-to-back composite (docs/design.md §12): splitting a ray anywhere
// and compositing its parts gives the whole ray's properties; the operator is associative,
// has the empty part as identity, and takes D from the front on ties.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fieldray/model/integrator.h"

namespace fieldray {
namespace {

struct Sample {
  double t, rho, j;
};

/// The sums of the integrator over samples [first, last] of one run.
RayPartial integrate(const std::vector<Sample>& s, std::size_t first, std::size_t last, double tau,
                     double gamma, bool phase) {
  PropertyIntegrator in(tau, gamma, phase);
  in.reset();
  in.begin(s[first].t, s[first].rho, s[first].j);
  for (std::size_t k = first + 1; k <= last; ++k) in.extend(s[k].t, s[k].rho, s[k].j);
  in.endRun();
  return in.partial();
}

void expectNear(const PropertySet& a, const PropertySet& b, double rel, const std::string& what) {
  const auto near = [&](double x, double y) {
    return std::abs(x - y) <= rel * (std::abs(x) + std::abs(y)) + 1e-300;
  };
  EXPECT_TRUE(near(a.M, b.M)) << what << " M " << a.M << " " << b.M;
  EXPECT_TRUE(near(a.D, b.D)) << what << " D " << a.D << " " << b.D;
  EXPECT_TRUE(near(a.Lambda, b.Lambda)) << what << " Λ " << a.Lambda << " " << b.Lambda;
  EXPECT_TRUE(near(a.A, b.A)) << what << " A " << a.A << " " << b.A;
  EXPECT_TRUE(near(a.I, b.I)) << what << " I " << a.I << " " << b.I;
  EXPECT_TRUE(near(a.C, b.C)) << what << " C " << a.C << " " << b.C;
}

TEST(RayPartial, AConstantSegmentMatchesTheClosedForms) {
  // ρ = 0.5 on [1, 3], γ = 2, τ = 1.5: Λ = ρ^γ L, A = 1 − e^(−τΛ), I = A/τ, C = 2, D = 1.
  const std::vector<Sample> s = {{1, 0.5, 1}, {2, 0.5, 1}, {3, 0.5, 1}};
  const double tau = 1.5, gamma = 2, lambda = 0.25 * 2, a = 1 - std::exp(-tau * lambda);
  const RayPartial front = integrate(s, 0, 1, tau, gamma, false);
  const RayPartial back = integrate(s, 1, 2, tau, gamma, false);
  const PropertySet p = finishPartial(compositeFrontToBack(front, back, tau), tau, false);
  EXPECT_NEAR(p.Lambda, lambda, 1e-15);
  EXPECT_NEAR(p.A, a, 1e-15);
  EXPECT_NEAR(p.I, a / tau, 1e-15);
  EXPECT_NEAR(p.C, 2, 1e-15);
  EXPECT_EQ(p.M, 0.5);
  EXPECT_EQ(p.D, 1);  // the first maximum: the front's
}

TEST(RayPartial, SplittingARayAnywhereCompositesToTheWholeRay) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (bool phase : {false, true}) {
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<Sample> s;
      double t = u(random);
      for (int k = 0; k < 40; ++k, t += 0.05 + 0.1 * u(random))
        s.push_back({t, k % 7 == 0 ? 0 : u(random), 0.2 + u(random)});
      const double tau = 0.5 + 3 * u(random), gamma = trial % 3 == 0 ? 1 : 0.5 + 4 * u(random);
      const PropertySet whole =
          finishPartial(integrate(s, 0, s.size() - 1, tau, gamma, phase), tau, phase);
      for (std::size_t cut : {std::size_t(1), std::size_t(13), std::size_t(38)}) {
        const RayPartial front = integrate(s, 0, cut, tau, gamma, phase);
        const RayPartial back = integrate(s, cut, s.size() - 1, tau, gamma, phase);
        expectNear(finishPartial(compositeFrontToBack(front, back, tau), tau, phase), whole, 1e-12,
                   "cut " + std::to_string(cut));
        // In any order of arrival, by their entries.
        RayPartial parts[2] = {back, front};
        expectNear(finishPartial(compositeByEntry(parts, 2, tau), tau, phase), whole, 1e-12,
                   "by entry");
      }
    }
  }
}

TEST(RayPartial, TheOperatorIsAssociativeWithTheEmptyPartAsIdentity) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> u(0, 1);
  const double tau = 2.5;
  auto part = [&](double entry) {
    RayPartial p;
    p.entry = entry;
    p.M = u(random) < 0.3 ? 0.5 : u(random);  // ties happen
    p.D = entry + u(random);
    p.Lambda = u(random);
    p.rhoIntegral = u(random);
    p.tRhoIntegral = p.rhoIntegral * (entry + 0.5);
    p.I = u(random);
    return p;
  };
  for (int trial = 0; trial < 100; ++trial) {
    const RayPartial a = part(1), b = part(2), c = part(3);
    const RayPartial left = compositeFrontToBack(compositeFrontToBack(a, b, tau), c, tau);
    const RayPartial right = compositeFrontToBack(a, compositeFrontToBack(b, c, tau), tau);
    EXPECT_EQ(left.M, right.M);
    EXPECT_EQ(left.D, right.D);
    EXPECT_NEAR(left.Lambda, right.Lambda, 1e-15);
    EXPECT_NEAR(left.I, right.I, 1e-15);
    EXPECT_NEAR(left.tRhoIntegral, right.tRhoIntegral, 1e-15);
    const RayPartial none;
    EXPECT_EQ(compositeFrontToBack(none, a, tau).I, a.I);
    EXPECT_EQ(compositeFrontToBack(a, none, tau).D, a.D);
  }
  // Ties: the front's D, as the sequential integrator keeps the first maximum.
  RayPartial front = part(1), back = part(2);
  back.M = front.M;
  EXPECT_EQ(compositeFrontToBack(front, back, tau).D, front.D);
}

}  // namespace
}  // namespace fieldray
