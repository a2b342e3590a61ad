// The model block and the lights as a scene gives them (docs/design.md §1): τ, γ, the
// sampling step, the phase function's mode and its lights.
#pragma once

#include "fieldray/math/geometry.h"

namespace fieldray {

enum class PhaseMode { None, Paper, Shaded };

struct LightDesc {
  Vec3d direction{0, 0, 1};  ///< unit, from the field towards the light
  double weight = 1;
};

struct ModelDesc {
  double tau = 1, gamma = 1;
  double step = 0.5;  ///< fraction of the smallest voxel spacing (analytic: longest side / 256)
  PhaseMode phase = PhaseMode::None;
  double ambient = 0.1;  ///< "shaded" only
};

/// The ray properties of docs/design.md §1 (what a colour channel can be driven by).
enum class Property { M, D, I, C, A };
const char* propertyName(Property p);

}  // namespace fieldray
