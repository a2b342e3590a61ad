// Per-pixel float channels of the ray properties (DESIGN §1), planar, row-major, y down.
#pragma once

#include <vector>

#include "fieldray/scene_desc.h"

namespace fieldray {

struct PropertyImage {
  int width = 0, height = 0;
  std::vector<float> M, D, I, C, A;

  PropertyImage() = default;
  PropertyImage(int w, int h)
      : width(w), height(h), M(std::size_t(w) * h), D(M.size()), I(M.size()), C(M.size()), A(M.size()) {}

  std::size_t pixelCount() const { return M.size(); }
  const std::vector<float>& channel(Property p) const {
    switch (p) {
      case Property::M: return M;
      case Property::D: return D;
      case Property::I: return I;
      case Property::C: return C;
      case Property::A: break;
    }
    return A;
  }
};

}  // namespace fieldray
