// Attributes (docs/design.md §1b): further fields f sampled on the emitter's own samples, with
// two properties per attribute tied to the density's ray properties:
//
//   a.peak = f(o + D·d)                    the attribute where the density peaks (0 when M = 0)
//   a.mean = ∫ w f dt / ∫ w dt,  w(t) = e^(−τΛ(t)) ρ(t)^γ j(t)
//                                          the attribute as the emitted light sees it
//
// AttributeSink sits in front of the density's sink and forwards every call to it unchanged, so
// M, D, I, C, A are bit-identical with and without attributes. It reads f at every sample the
// integrator takes (a.peak is f at exactly the t that D records) and integrates w over each
// segment in closed form from the segment's Λ: ∫_seg w = j̄ e^(−τΛ0) (1 − e^(−τΔΛ))/τ. f is
// taken as the mean of its two end values on the segment, exact where f is constant and
// O(h²) overall.
// Pure math: no Embree or OpenVDB.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "fieldray/model/integrator.h"

namespace fieldray {

/// The most attributes one scene may carry (AttributeSink's fixed scratch).
inline constexpr int kMaxAttributes = 16;
/// The longest attribute name: its channels NAME.peak and NAME.mean stay far inside the 255
/// bytes of an EXR channel name.
inline constexpr std::size_t kMaxAttributeName = 64;

/// One attribute's sums over a contiguous part of a ray (docs/design.md §12 composes them).
struct AttributePartial {
  double peak = 0;      ///< f at the part's peak sample
  double weighted = 0;  ///< ∫ w f dt, w with the part's own transmittance e^(−τΛ_part)
  double weight = 0;    ///< ∫ w dt
};

/// The composite of `count` attributes of two adjacent parts (front ends where back starts),
/// given the parts' density sums: the peak value travels with M (ties to the front, as D
/// does), the back's integrals are seen through the front's transmittance e^(−τΛ_front).
inline void compositeAttributes(const RayPartial& front, const AttributePartial* frontAttr,
                                const RayPartial& back, const AttributePartial* backAttr, int count,
                                double tau, AttributePartial* out) {
  if (back.empty()) {
    for (int k = 0; k < count; ++k) out[k] = frontAttr[k];
    return;
  }
  if (front.empty()) {
    for (int k = 0; k < count; ++k) out[k] = backAttr[k];
    return;
  }
  const bool frontPeak = front.M >= back.M;
  const double seen = std::exp(-tau * front.Lambda);
  for (int k = 0; k < count; ++k) {
    AttributePartial a;
    a.peak = frontPeak ? frontAttr[k].peak : backAttr[k].peak;
    a.weighted = frontAttr[k].weighted + seen * backAttr[k].weighted;
    a.weight = frontAttr[k].weight + seen * backAttr[k].weight;
    out[k] = a;
  }
}

/// The composite of one ray's parts given in any order, with `count` attributes per part
/// (attributes[r · count + k]): front to back by entry, as compositeByEntry; the attributes'
/// composite goes to out[0 … count).
inline RayPartial compositeByEntry(const RayPartial* parts, const AttributePartial* attributes,
                                   int partCount, int count, double tau, AttributePartial* out) {
  int order[256];
  std::vector<int> heapOrder;
  int* index = order;
  if (partCount > 256) {
    heapOrder.resize(std::size_t(partCount));
    index = heapOrder.data();
  }
  for (int r = 0; r < partCount; ++r) index[r] = r;
  std::stable_sort(index, index + partCount,
                   [&](int a, int b) { return parts[a].entry < parts[b].entry; });
  RayPartial ray;
  AttributePartial joined[kMaxAttributes];
  for (int k = 0; k < count; ++k) out[k] = AttributePartial{};
  for (int n = 0; n < partCount; ++n) {
    const int r = index[n];
    compositeAttributes(ray, out, parts[r], attributes + std::size_t(r) * count, count, tau,
                        joined);
    for (int k = 0; k < count; ++k) out[k] = joined[k];
    ray = compositeFrontToBack(ray, parts[r], tau);
  }
  return ray;
}

/// a.peak and a.mean of a whole ray from its composite parts.
struct AttributeValues {
  double peak = 0, mean = 0;
};
inline AttributeValues finishAttribute(const RayPartial& ray, const AttributePartial& a) {
  AttributeValues out;
  out.peak = ray.M == 0 ? 0 : a.peak;
  out.mean = a.weight > 0 ? a.weighted / a.weight : 0;
  return out;
}

/// Every segment start is owned (one process traces the whole ray).
struct OwnsEverySegment {
  bool owns(double) const { return true; }
};

/// A sink for marchSpan and the exact paths (field/ray_march.h) that integrates `count`
/// attributes beside the density sink `inner`, which it forwards every call to unchanged.
/// `base` is the PropertyIntegrator at the end of that chain (inner itself, or the one an
/// OwnedSegments feeds): its running Λ and peak are read, never changed. `values(t, f)`
/// writes the attributes' raw values at ray parameter t into f[0 … count).
///
/// Each segment of the march is integrated whole by the owner of its start (`owner.owns(t)`,
/// docs/design.md §12), with its own closed-form Λ: when OwnedSegments cuts a tet's segment at
/// a slab plane, the front part still carries the whole segment's attribute integrals, and
/// the sums are the single process's to rounding. A value that is not finite (a point
/// outside an attribute's mesh) counts as missing: its segments take the other end's value,
/// or drop out of both integrals.
template <class Inner, class ValuesFn, class Owner = OwnsEverySegment>
class AttributeSink {
 public:
  AttributeSink(Inner& inner, const PropertyIntegrator& base, const ValuesFn& values, int count,
                Owner owner = {})
      : inner_(inner),
        base_(base),
        values_(values),
        count_(count),
        tau_(base.tau()),
        gamma_(base.gamma()),
        powG1_(base.gamma() + 1),
        owner_(owner) {}

  /// Clears the sums for a new ray (the base is reset by its owner).
  void reset() {
    for (int k = 0; k < count_; ++k) parts_[k] = AttributePartial{};
    transmittance_ = 1, lambdaSeen_ = 0;
  }
  const AttributePartial* parts() const { return parts_; }

  bool inRun() const { return inner_.inRun(); }
  double lastT() const { return inner_.lastT(); }
  bool done() const { return inner_.done(); }

  void begin(double t, double rho, double j = 1) {
    const double peakBefore = base_.peakValue();
    inner_.begin(t, rho, j);
    t_ = t, rho_ = rho, rhoG1_ = powG1_(rho), j_ = j;
    values_(t, f_);
    notePeak(peakBefore, f_, f_);
  }

  void extend(double t, double rho, double j = 1) {
    const double peakBefore = base_.peakValue(), lambdaBefore = base_.lambda();
    inner_.extend(t, rho, j);
    double f[kMaxAttributes];
    values_(t, f);
    const double rhoG1 = powG1_(rho);
    if (t > t_ && owner_.owns(t_)) {
      // ∫ e^(−τΛ) ρ^γ over the segment, seen through the part's Λ at its start.
      const double dLambda = segmentLambda(t - t_, rho_, rho, rhoG1_, rhoG1, gamma_);
      if (dLambda > 0) {
        // e^(−τΛ0) carried from the last segment (one expm1 a sample); recomputed where the
        // base's Λ moved without this sink (a slab's pieces it did not count).
        if (lambdaBefore != lambdaSeen_) transmittance_ = std::exp(-tau_ * lambdaBefore);
        const double e = tau_ > 0 ? std::expm1(-tau_ * dLambda) : 0;
        const double w = 0.5 * (j_ + j) * transmittance_ * (tau_ > 0 ? -e / tau_ : dLambda);
        transmittance_ *= 1 + e;
        lambdaSeen_ = lambdaBefore + dLambda;
        for (int k = 0; k < count_; ++k) {
          const bool a = std::isfinite(f_[k]), b = std::isfinite(f[k]);
          if (!a && !b) continue;
          const double mean = a && b ? 0.5 * (f_[k] + f[k]) : a ? f_[k] : f[k];
          parts_[k].weighted += w * mean;
          parts_[k].weight += w;
        }
      }
    }
    notePeak(peakBefore, f_, f);
    t_ = t, rho_ = rho, rhoG1_ = rhoG1, j_ = j;
    for (int k = 0; k < count_; ++k) f_[k] = f[k];
  }

  void endRun() {
    const double peakBefore = base_.peakValue();
    inner_.endRun();  // OwnedSegments may hand a lone sample on only now
    notePeak(peakBefore, f_, f_);
  }

 private:
  /// After a call that raised the base's peak: the attributes at its D, which is the newest
  /// sample (fNew), the one before (fOld, a segment forwarded late), or a cut (read there).
  void notePeak(double peakBefore, const double* fOld, const double* fNew) {
    if (!(base_.peakValue() > peakBefore)) return;
    const double d = base_.peakT();
    double f[kMaxAttributes];
    const double* at = fNew;
    if (d != lastT() && d == t_) {
      at = fOld;
    } else if (d != lastT()) {
      values_(d, f);
      at = f;
    }
    for (int k = 0; k < count_; ++k) parts_[k].peak = std::isfinite(at[k]) ? at[k] : 0;
  }

  Inner& inner_;
  const PropertyIntegrator& base_;
  const ValuesFn& values_;
  int count_;
  double tau_, gamma_;
  PowerFunction powG1_;
  Owner owner_;
  double t_ = 0, rho_ = 0, rhoG1_ = 0, j_ = 1;
  double transmittance_ = 1, lambdaSeen_ = 0;  ///< e^(−τΛ) at Λ = lambdaSeen_
  double f_[kMaxAttributes] = {};
  AttributePartial parts_[kMaxAttributes];
};

}  // namespace fieldray
