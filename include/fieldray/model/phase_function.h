// The gradient phase function of eq. 8: j(x) = Σ_i w_i max(0, ∇ρ(x)·L_i).
// "paper" uses the raw gradient of ρ in fitted-world units, as the paper writes it; "shaded"
// uses the unit gradient plus an ambient term, so brightness does not depend on the field's
// scale. L_i is the light's `direction`: the unit vector from the field towards the light.
#pragma once

#include <cmath>
#include <vector>

#include "fieldray/model/model_desc.h"

namespace fieldray {

class PhaseFunction {
 public:
  PhaseFunction(PhaseMode mode, std::vector<LightDesc> lights, double ambient)
      : mode_(mode), lights_(std::move(lights)), ambient_(ambient) {}

  bool enabled() const { return mode_ != PhaseMode::None; }

  double operator()(const Vec3d& gradient) const {
    double scale = 1, j = 0;
    if (mode_ == PhaseMode::Shaded) {
      const double length = gradient.length();
      if (length == 0) return ambient_;
      scale = 1 / length;
      j = ambient_;
    }
    for (const LightDesc& light : lights_) {
      const double cosine = scale * gradient.dot(light.direction);
      if (cosine > 0) j += light.weight * cosine;
    }
    return j;
  }

 private:
  PhaseMode mode_;
  std::vector<LightDesc> lights_;
  double ambient_;
};

}  // namespace fieldray
