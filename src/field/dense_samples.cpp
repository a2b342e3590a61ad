#include "fieldray/field/dense_samples.h"

#include <stdexcept>

namespace fieldray {

DenseSamples::DenseSamples(int nx, int ny, int nz, float fill)
    : nx_(nx), ny_(ny), nz_(nz), sliceSize_(std::size_t(nx) * ny) {
  if (nx < 2 || ny < 2 || nz < 2)
    throw std::logic_error("DenseSamples needs >= 2 samples per axis");
  values_.assign(sliceSize_ * nz, fill);
}

}  // namespace fieldray
