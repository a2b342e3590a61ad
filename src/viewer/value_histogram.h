// The distribution of a field's values for the viewer's range and transfer editor: the field
// sampled on a regular lattice over its extent through its own ray sampler, so every field
// type (dense or sparse grids, meshes, analytic charges) is counted alike, in proportion to
// the volume each value fills rather than to how it is stored.
#pragma once

#include <vector>

#include "fieldray/trace/render_inputs.h"

namespace fieldray {

struct ValueHistogram {
  double lo = 0, hi = 1;       ///< the data's value range, split into counts.size() equal bins
  std::vector<double> counts;  ///< samples per bin (NaN samples, outside a mesh, not counted)
};

/// `bins` bins of the field sampled at lattice³ points of the fitted extent (at most ~110k
/// samples: cheap beside a render).
ValueHistogram valueHistogram(const SceneData& data, int bins = 64, int lattice = 48);

}  // namespace fieldray
