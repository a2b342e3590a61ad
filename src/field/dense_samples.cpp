#include "fieldray/field/dense_samples.h"

#include <stdexcept>

namespace fieldray {

DenseSamples::DenseSamples(int nx, int ny, int nz, float fill)
    : nx_(nx), ny_(ny), nz_(nz), sliceSize_(std::size_t(nx) * ny) {
  if (nx < 2 || ny < 2 || nz < 2)
    throw std::logic_error("DenseSamples needs >= 2 samples per axis");
  owned_.assign(sliceSize_ * nz, fill);
  values_ = owned_.data();
}

DenseSamples DenseSamples::borrow(int nx, int ny, int nz, const float* values,
                                  std::shared_ptr<const void> owner) {
  if (nx < 2 || ny < 2 || nz < 2 || !values || !owner)
    throw std::logic_error("DenseSamples::borrow needs >= 2 samples per axis and an owner");
  DenseSamples s;
  s.nx_ = nx;
  s.ny_ = ny;
  s.nz_ = nz;
  s.sliceSize_ = std::size_t(nx) * ny;
  s.owner_ = std::move(owner);
  s.values_ = values;
  return s;
}

DenseSamples& DenseSamples::operator=(const DenseSamples& other) {
  if (this == &other) return *this;
  nx_ = other.nx_;
  ny_ = other.ny_;
  nz_ = other.nz_;
  first_ = other.first_;
  sliceSize_ = other.sliceSize_;
  owned_ = other.owned_;
  owner_ = other.owner_;
  values_ = owner_ ? other.values_ : owned_.data();
  return *this;
}

float* DenseSamples::data() {
  if (owner_) throw std::logic_error("DenseSamples: borrowed samples are read-only");
  return owned_.data();
}

}  // namespace fieldray
