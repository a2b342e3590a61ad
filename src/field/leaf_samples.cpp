#include "fieldray/field/leaf_samples.h"

#include <stdexcept>

namespace fieldray {

void LeafSamples::addLeaf(int ox, int oy, int oz, const float* values) {
  if (!index_.emplace(keyOf(ox, oy, oz), values).second)
    throw std::logic_error("two leaves at one origin");
}

void LeafSamples::cornersAcrossLeaves(int i, int j, int k, Cache& cache, float v[8]) const {
  // Bit a of `crossing` is set where the cell's +1 corner lies in the next leaf along axis a;
  // corner n then reads leaf n & crossing, so a face cell (the common case) looks up two.
  const int ox = i & 7, oy = j & 7, oz = k & 7;
  const int crossing = (ox == 7) | (oy == 7) << 1 | (oz == 7) << 2;
  const float* leaves[8];
  for (int n = 0; n < 8; ++n)
    if ((n & ~crossing) == 0)
      leaves[n] = leafOf(i + (n & 1), j + (n >> 1 & 1), k + (n >> 2), cache);
  const int x[2] = {ox * kX, ((ox + 1) & 7) * kX}, y[2] = {oy * kY, ((oy + 1) & 7) * kY};
  const int z[2] = {oz, (oz + 1) & 7};
  for (int n = 0; n < 8; ++n) {
    const float* leaf = leaves[n & crossing];
    v[n] = leaf ? leaf[x[n & 1] + y[n >> 1 & 1] + z[n >> 2]] : background_;
  }
}

}  // namespace fieldray
