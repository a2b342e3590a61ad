// The ray-property integrator of docs/design.md §1: pure math, no Embree or OpenVDB.
//
// Traversal hands it the density ρ at a sequence of ray parameters t, front to back, grouped
// in runs (one run per interval of S). Between consecutive samples of a run ρ is taken to be
// linear, and every property is integrated over that segment in closed form, so the result
// is exact whenever ρ really is linear along the segment (a linear tetrahedron, a grid whose
// samples are a linear function of position) independently of the step, and converges as the
// step shrinks otherwise.
//
//   M  max ρ over S                     D  first t where ρ = M (a linear segment peaks at an end)
//   Λ  ∫ ρ^γ dt                         A  1 − e^(−τΛ)
//   I  ∫ e^(−τΛ(t)) ρ^γ j dt            C  ∫ t ρ dt / ∫ ρ dt
//
// With j ≡ 1 the intensity is I = A/τ exactly (docs/design.md §1), so no transmittance is tracked.
// With a phase function, j is averaged over each segment: ∫_seg e^(−τΛ) ρ^γ j ≈ j̄ (T0 − T1)/τ.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace fieldray {

/// The properties of one ray. Λ is kept for the x-ray model; all are 0 for a miss.
struct PropertySet {
  double M = 0, D = 0, Lambda = 0, A = 0, I = 0, C = 0;
};

/// What a ray's properties are made of, over any contiguous part of the ray: the sums the
/// integrator keeps, before finish() turns them into M, D, I, C, A. Parts combine front to
/// back by compositeFrontToBack (docs/design.md §12), so a ray split across machines (or
/// bricks) gives the properties of the whole ray.
struct RayPartial {
  double entry = HUGE_VAL;  ///< t of the part's first sample; HUGE_VAL: no sample
  double M = 0, D = 0;      ///< peak ρ and the first t where it is reached
  double Lambda = 0;        ///< ∫ ρ^γ dt
  double rhoIntegral = 0;   ///< ∫ ρ dt
  double tRhoIntegral = 0;  ///< ∫ t ρ dt
  double I = 0;             ///< with a phase function: ∫ e^(−τΛ_part(t)) ρ^γ j dt
  bool empty() const { return entry == HUGE_VAL; }
};

/// The associative front-to-back operator on ray parts (front ends where back starts):
/// M = max with D from the first maximum (the front's on ties), Λ and the integrals add,
/// I = I_front + e^(−τΛ_front) · I_back. An empty part is the identity.
inline RayPartial compositeFrontToBack(const RayPartial& front, const RayPartial& back,
                                       double tau) {
  if (back.empty()) return front;
  if (front.empty()) return back;
  RayPartial out;
  out.entry = front.entry < back.entry ? front.entry : back.entry;
  const bool frontPeak = front.M >= back.M;
  out.M = frontPeak ? front.M : back.M;
  out.D = frontPeak ? front.D : back.D;
  out.Lambda = front.Lambda + back.Lambda;
  out.rhoIntegral = front.rhoIntegral + back.rhoIntegral;
  out.tRhoIntegral = front.tRhoIntegral + back.tRhoIntegral;
  out.I = front.I + std::exp(-tau * front.Lambda) * back.I;
  return out;
}

/// The composite of one ray's parts given in any order: front to back by their entry t (each
/// part is a contiguous stretch of the ray, so the entries order them).
inline RayPartial compositeByEntry(RayPartial* parts, int count, double tau) {
  std::sort(parts, parts + count,
            [](const RayPartial& a, const RayPartial& b) { return a.entry < b.entry; });
  RayPartial out;
  for (int k = 0; k < count; ++k) out = compositeFrontToBack(out, parts[k], tau);
  return out;
}

/// The properties of a whole ray from its composite part.
inline PropertySet finishPartial(const RayPartial& p, double tau, bool withPhase) {
  PropertySet out;
  out.M = p.M;
  out.D = p.M == 0 ? 0 : p.D;
  out.Lambda = p.Lambda;
  out.A = -std::expm1(-tau * p.Lambda);
  out.I = withPhase ? p.I : out.A / tau;
  out.C = p.rhoIntegral > 0 ? p.tRhoIntegral / p.rhoIntegral : 0;
  return out;
}

/// ρ^p with a fast path for the small integer exponents users pick (γ = 1, 5, 10 → p = γ+1).
class PowerFunction {
 public:
  explicit PowerFunction(double exponent)
      : exponent_(exponent),
        integer_(exponent == std::floor(exponent) && exponent >= 1 && exponent <= 64 ? int(exponent)
                                                                                     : 0),
        // x^(n + 1/2) as x^n · √x: std::pow was half of a γ = 1.5 render (two-charges.json).
        halfInteger_(!integer_ && 2 * exponent == std::floor(2 * exponent) && exponent > 0 &&
                             exponent <= 64
                         ? int(exponent - 0.5)
                         : -1) {}
  [[gnu::always_inline]] double operator()(double x) const {
    switch (integer_) {  // unrolled where it is small: the same products in the same order
      case 1:
        return x;
      case 2:
        return fixedPower<2>(x);
      case 3:
        return fixedPower<3>(x);
      case 4:
        return fixedPower<4>(x);
      case 5:
        return fixedPower<5>(x);
      case 6:
        return fixedPower<6>(x);
      case 7:
        return fixedPower<7>(x);
      case 8:
        return fixedPower<8>(x);
      case 11:
        return fixedPower<11>(x);
      default:
        break;
    }
    if (integer_) return integerPower(x, integer_);
    if (halfInteger_ >= 0) return integerPower(x, halfInteger_) * std::sqrt(x);
    return std::pow(x, exponent_);
  }

 private:
  template <int N>
  static double fixedPower(double x) {  // the loop below, unrolled for a constant N
    return integerPower(x, N);
  }
  [[gnu::always_inline]] static double integerPower(double x, int n) {
    double result = 1, base = x;
    for (; n; n >>= 1, base *= base)
      if (n & 1) result *= base;
    return result;
  }
  double exponent_;
  int integer_;
  int halfInteger_;
};

/// ∫ ρ^γ over a segment of length h on which ρ is linear from a to b (aG1 = a^(γ+1), bG1 =
/// b^(γ+1)): h (bG1 − aG1) / ((γ+1)(b − a)); near b = a the difference quotient cancels, and
/// the trapezoid of ρ^γ is exact to O((b−a)²).
[[gnu::always_inline]] inline double segmentLambda(double h, double a, double b, double aG1,
                                                   double bG1, double gamma) {
  const double diff = b - a, scale = a > b ? a : b;
  if (std::abs(diff) > 1e-6 * scale) return h * (bG1 - aG1) / ((gamma + 1) * diff);
  const double aG = a > 0 ? aG1 / a : 0, bG = b > 0 ? bG1 / b : 0;
  return 0.5 * h * (aG + bG);
}

/// Accumulates PropertySet over linear segments. One instance per thread; reset per ray.
class PropertyIntegrator {
 public:
  PropertyIntegrator(double tau, double gamma, bool withPhase)
      : tau_(tau), gamma_(gamma), powG1_(gamma + 1), withPhase_(withPhase) {}

  /// Where a run ended and the totals then (kept when recordRunEnds(true); for compositing
  /// surfaces, which sit at run ends).
  struct RunEnd {
    double t, intensity;
  };
  void recordRunEnds(bool on) { record_ = on; }
  const std::vector<RunEnd>& runEnds() const { return runEnds_; }

  void reset() {
    runEnds_.clear();
    p_ = PropertySet{};
    entry_ = HUGE_VAL;
    rhoIntegral_ = 0;
    tRhoIntegral_ = 0;
    transmittance_ = 1;
    open_ = false;
  }

  /// Starts a run (a new interval of S) at t with density rho (and phase value j).
  void begin(double t, double rho, double j = 1) {
    ++samples_;
    if (entry_ == HUGE_VAL) entry_ = t;
    t_ = t;
    rho_ = rho;
    rhoG1_ = powG1_(rho);
    j_ = j;
    open_ = true;
    notePeak(t, rho);
  }

  /// Extends the current run with a linear segment to (t, rho). t must not decrease.
  [[gnu::always_inline]] void extend(double t, double rho, double j = 1) {
    ++samples_;
    const double h = t - t_;
    const double rhoG1 = powG1_(rho);
    if (h > 0) {
      const double a = rho_, b = rho;
      const double lambda = segmentLambda(h, a, b, rhoG1_, rhoG1, gamma_);
      if (withPhase_) {
        const double t1 = transmittance_ * std::exp(-tau_ * lambda);
        p_.I += 0.5 * (j_ + j) * (transmittance_ - t1) / tau_;
        transmittance_ = t1;
      }
      p_.Lambda += lambda;
      rhoIntegral_ += 0.5 * h * (a + b);
      // ∫ t ρ dt with t = t0 + s, ρ linear in s: t0 h (a+b)/2 + h² (a + 2b)/6
      tRhoIntegral_ += h * (t_ * 0.5 * (a + b) + h * (a + 2 * b) / 6);
    }
    t_ = t;
    rho_ = rho;
    rhoG1_ = rhoG1;
    j_ = j;
    notePeak(t, rho);
  }

  /// Closes the current run; the next begin() starts a disjoint interval of S.
  void endRun() {
    if (record_ && open_)
      runEnds_.push_back({t_, withPhase_ ? p_.I : -std::expm1(-tau_ * p_.Lambda) / tau_});
    open_ = false;
  }
  bool inRun() const { return open_; }
  /// Sinks of marchSpan may stop a ray early; the integrator needs the whole ray.
  static constexpr bool done() { return false; }
  /// Samples taken since construction (all rays), for throughput figures.
  unsigned long long samples() const { return samples_; }
  double lastT() const { return t_; }
  /// The running peak M and Λ (attribute_integrator.h follows them).
  double peakValue() const { return p_.M; }
  double peakT() const { return p_.D; }
  double lambda() const { return p_.Lambda; }

  /// The sums so far, as one part of the ray.
  RayPartial partial() const {
    RayPartial out;
    out.entry = entry_;
    out.M = p_.M;
    out.D = p_.D;
    out.Lambda = p_.Lambda;
    out.rhoIntegral = rhoIntegral_;
    out.tRhoIntegral = tRhoIntegral_;
    out.I = p_.I;
    return out;
  }
  PropertySet finish() const { return finishPartial(partial(), tau_, withPhase_); }
  double tau() const { return tau_; }
  double gamma() const { return gamma_; }
  bool withPhase() const { return withPhase_; }

 private:
  void notePeak(double t, double rho) {
    if (rho > p_.M) {
      p_.M = rho;
      p_.D = t;
    }
  }

  double tau_, gamma_;
  PowerFunction powG1_;
  bool withPhase_;
  PropertySet p_;
  double rhoIntegral_ = 0, tRhoIntegral_ = 0, transmittance_ = 1;
  double t_ = 0, rho_ = 0, rhoG1_ = 0, j_ = 1, entry_ = HUGE_VAL;
  bool open_ = false;
  unsigned long long samples_ = 0;
  bool record_ = false;
  std::vector<RunEnd> runEnds_;
};

}  // namespace fieldray
