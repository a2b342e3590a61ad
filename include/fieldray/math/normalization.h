// Raw value → density, written once (docs/design.md §1). By default the linear range,
// ρ = clamp((v − lo)/(hi − lo), 0, 1); with `field.transfer` a piecewise-linear transfer
// function through knots (v0, ρ0) … (vn, ρn), constant beyond its ends. Either way ρ(v) is
// piecewise linear in v, and bends only at known values (lo and hi, or the knots): where the
// field is linear along a segment, splitting it at those values keeps ρ linear on every piece,
// so the integrator stays exact (the idea of Moreland & Angel's exact pre-integration). The
// map is a view setting: a field only reports the range of its data (the default range), and
// the view's `field.range` or `field.transfer` replaces it without reloading anything.
#pragma once

#include <algorithm>
#include <vector>

#include "fieldray/math/geometry.h"

namespace fieldray {

/// ρ of a raw value v; NaN reads as 0, +Inf as 1.
inline double normalizeDensity(double v, double lo, double invSpan) {
  const double r = (v - lo) * invSpan;
  return r > 0 ? (r < 1 ? r : 1) : 0;  // NaN fails "r > 0" and becomes 0
}

/// The linear range as its own type, for the sampling loops (Normalization::visit).
struct RangeDensityMap {
  double lo, invSpan, hi;
  double density(double v) const { return normalizeDensity(v, lo, invSpan); }
  double slope(double) const { return invSpan; }
  /// The piece of the map v falls on (below lo, inside, from hi on): ρ can only bend between
  /// two values on different pieces, a test of one comparison per sample.
  int piece(double v) const { return int(v > lo) + int(v >= hi); }
  template <class BendFn>
  void forEachBend(double va, double vb, BendFn&& bend) const {
    if (va < vb) {
      if (lo > va && lo < vb) bend(lo);
      if (hi > va && hi < vb && invSpan > 0) bend(hi);
    } else if (va > vb) {
      if (hi < va && hi > vb && invSpan > 0) bend(hi);
      if (lo < va && lo > vb) bend(lo);
    }
  }
};

struct TransferDensityMap;

struct Normalization {
  double lo = 0, invSpan = 1;  ///< invSpan = 1/(hi − lo), 0 for an empty range
  double hiValue = 1;          ///< hi()
  /// A transfer function when not empty: knot values, strictly increasing, and their
  /// densities in [0, 1]. lo and invSpan then span the knots (for slices and metadata).
  std::vector<double> knotValue, knotDensity;

  static Normalization over(const ValueRange& range) {
    const bool span = range.hi > range.lo;
    return {range.lo, span ? 1 / (range.hi - range.lo) : 0, span ? range.hi : range.lo, {}, {}};
  }
  /// The transfer function through `knots` (at least two, values strictly increasing).
  static Normalization transfer(const std::vector<std::pair<double, double>>& knots);

  bool isTransfer() const { return !knotValue.empty(); }
  double hi() const { return hiValue; }

  double density(double v) const {
    return isTransfer() ? transferDensity(v) : normalizeDensity(v, lo, invSpan);
  }
  /// dρ/dv at v, for the gradient phase function: 1/(hi − lo) for the range (its clamp is
  /// ignored, as it always was), the slope of v's piece for a transfer function (0 beyond it).
  double slope(double v) const { return isTransfer() ? transferSlope(v) : invSpan; }

  /// Calls fn with the map as RangeDensityMap or TransferDensityMap: each has density(v),
  /// slope(v), piece(v) (values on one piece have no bend between them) and
  /// forEachBend(va, vb, bend), which calls bend(u) for every value u strictly between va and
  /// vb where ρ bends (lo and hi, or the knots), ordered from va towards vb.
  /// Sampling loops are compiled once per map type, with no test per sample.
  template <class Fn>
  decltype(auto) visit(Fn&& fn) const;

  double transferDensity(double v) const;
  double transferSlope(double v) const;
};

struct TransferDensityMap {
  const Normalization* map;
  double density(double v) const { return map->transferDensity(v); }
  double slope(double v) const { return map->transferSlope(v); }
  int piece(double v) const {
    const std::vector<double>& knots = map->knotValue;
    return int(std::upper_bound(knots.begin(), knots.end(), v) - knots.begin());
  }
  template <class BendFn>
  void forEachBend(double va, double vb, BendFn&& bend) const {
    const std::vector<double>& knots = map->knotValue;
    const int n = int(knots.size());
    if (va < vb) {
      for (int k = 0; k < n; ++k)
        if (knots[k] > va && knots[k] < vb) bend(knots[k]);
    } else if (va > vb) {
      for (int k = n - 1; k >= 0; --k)
        if (knots[k] < va && knots[k] > vb) bend(knots[k]);
    }
  }
};

template <class Fn>
decltype(auto) Normalization::visit(Fn&& fn) const {
  if (isTransfer()) return fn(TransferDensityMap{this});
  return fn(RangeDensityMap{lo, invSpan, hiValue});
}

}  // namespace fieldray
