#include "fieldray/field/brick_samples.h"

#include <stdexcept>

namespace fieldray {

void BrickSamples::allocate(const std::vector<std::array<int, 3>>& leafOrigins) {
  index_.clear();
  index_.reserve(leafOrigins.size());
  for (std::size_t b = 0; b < leafOrigins.size(); ++b) {
    const auto& o = leafOrigins[b];
    if (!index_.emplace(keyOf(o[0], o[1], o[2]), std::uint32_t(b)).second)
      throw std::logic_error("two bricks for one leaf");
  }
  count_ = leafOrigins.size();
  values_.reset(new float[count_ * kValues]);  // uninitialised: the caller fills every value
}

}  // namespace fieldray
