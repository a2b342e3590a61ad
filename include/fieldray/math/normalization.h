// Value normalisation, written once (docs/design.md §1): ρ = clamp((v − lo)/(hi − lo), 0, 1).
// The range is a view setting: a field only reports the range of its data (the default), and
// the view's `field.range` replaces it without reloading anything.
#pragma once

#include "fieldray/math/geometry.h"

namespace fieldray {

/// ρ of a raw value v; NaN reads as 0, +Inf as 1.
inline double normalizeDensity(double v, double lo, double invSpan) {
  const double r = (v - lo) * invSpan;
  return r > 0 ? (r < 1 ? r : 1) : 0;  // NaN fails "r > 0" and becomes 0
}

struct Normalization {
  double lo = 0, invSpan = 1;  ///< invSpan = 1/(hi − lo), 0 for an empty range

  static Normalization over(const ValueRange& range) {
    return {range.lo, range.hi > range.lo ? 1 / (range.hi - range.lo) : 0};
  }
  double hi() const { return lo + (invSpan > 0 ? 1 / invSpan : 0); }
  double density(double v) const { return normalizeDensity(v, lo, invSpan); }
};

}  // namespace fieldray
