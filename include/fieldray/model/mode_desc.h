// The models a scene can render in (docs/design.md §4) and their blocks, as plain data: the
// emitter (§1), the threshold surface of v, cross-section slices, x-ray.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fieldray/math/geometry.h"

namespace fieldray {

enum class Mode { Emitter, Threshold, Slice, Xray };
/// The scene file's name of a mode ("emitter", "threshold", "slice", "xray").
const char* modeName(Mode mode);

/// Threshold rendering (Figure 8): the surface where v crosses `value`, or either bound of
/// a window [lo, hi] (Figure 3a). Values in the field's raw units.
struct ThresholdDesc {
  bool window = false;
  double value = 0, lo = 0, hi = 0;
  Vec3d color{0.85, 0.85, 0.85};
  bool colorByValue = false;  ///< hue of ρ at the hit instead of `color`
  double ambient = 0.15;
};

/// A cross-section plane: point and unit normal, or an axis shorthand resolved at build
/// (`at` is the fraction of the extent along the axis, in the fitted world).
struct SlicePlane {
  std::string path;
  Vec3d point{0, 0, 0}, normal{0, 0, 1};
  int axis = -1;  ///< 0, 1, 2 for x, y, z shorthands
  double at = 0.5;
};

/// Cross-section rendering (Figure 7).
struct SliceDesc {
  std::vector<SlicePlane> planes;
  bool hue = false;                 ///< colour by hue (240° → 0°) instead of grey
  std::optional<ValueRange> range;  ///< raw values mapped to 0 and 1; default the field's range
  bool emitter = false;             ///< also show the emitter in the half-space behind the planes
  double opacity = 1;               ///< of the planes over the emitter
};

struct XrayDesc {
  bool invert = false;  ///< R,G,B = A (light on dark) instead of e^(−τΛ)
};

}  // namespace fieldray
