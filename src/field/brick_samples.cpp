#include "fieldray/field/brick_samples.h"

#include <stdexcept>

namespace fieldray {

std::size_t BrickSamples::addBrick(int ox, int oy, int oz) {
  const std::size_t index = brickCount();
  if (!index_.emplace(keyOf(ox, oy, oz), std::uint32_t(index)).second)
    throw std::logic_error("a brick was added twice");
  values_.resize(values_.size() + kValues, background_);
  return index;
}

}  // namespace fieldray
