// The paper's other models (issue #6), beside the emitter of render.h:
//  - threshold: the surface where the field crosses a value (or a window's bound), found
//    exactly per segment by bisection on the interpolated field, shaded from its gradient;
//  - slice: cross-section planes texture-mapped with the field.
// (The x-ray model shares the emitter's traversal: it is a colour mapping of Λ, A.)
#pragma once

#include <vector>

#include "fieldray/scene.h"

namespace fieldray {

struct ThresholdImage {
  int width = 0, height = 0;
  std::vector<float> rgb;         ///< interleaved, shaded
  std::vector<float> Z, A;        ///< hit distance (0 on a miss); 1 on a hit, 0 on a miss
  std::vector<float> Nx, Ny, Nz;  ///< unit normal, facing the viewer (0 on a miss)
};

ThresholdImage renderThreshold(const Scene& scene);

struct SliceImage {
  int width = 0, height = 0;
  std::vector<float> rgb;      ///< interleaved: the planes (over the emitter when asked)
  std::vector<float> V, Z, A;  ///< raw field value at the first plane hit in S, its distance, hit
};

/// The planes alone; main composites them over an emitter render when slices.emitter is on.
SliceImage renderSlices(const Scene& scene);

}  // namespace fieldray
