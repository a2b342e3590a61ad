// The scalar a multi-component data array renders as: the Euclidean norm of each tuple
// (ParaView's "Magnitude", what a user of a velocity or displacement array expects first).
// Every reader of VTK, VTU and Gmsh arrays reduces through it, so one file gives one field
// whichever reader opens it.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace fieldray {

/// |v| of each of the tuples in `all` (interleaved, `components` values a tuple); one
/// component is returned as it is, signs kept.
inline std::vector<double> tupleMagnitudes(std::vector<double> all, int components) {
  if (components <= 1) return all;
  const std::size_t tuples = all.size() / std::size_t(components);
  for (std::size_t i = 0; i < tuples; ++i) {
    // Scaled by the largest component, as hypot does: finite tuples near 1e308 stay finite.
    const double* v = &all[i * components];
    double largest = 0, sum = 0;
    bool nan = false;  // a missing component (NaN) makes a missing value, as a scalar's does
    for (int c = 0; c < components; ++c) {
      nan |= std::isnan(v[c]);
      largest = std::max(largest, std::abs(v[c]));
    }
    for (int c = 0; c < components && largest > 0; ++c) sum += (v[c] / largest) * (v[c] / largest);
    all[i] = nan ? std::nan("") : largest * std::sqrt(sum);
  }
  all.resize(tuples);
  return all;
}

}  // namespace fieldray
