#include "fieldray/field/leaf_samples.h"

#include <algorithm>
#include <stdexcept>

namespace fieldray {

LeafSamples::LeafSamples(float background, std::shared_ptr<const void> owner,
                         std::size_t ownerBytes)
    : background_(background), owner_(std::move(owner)), ownerBytes_(ownerBytes) {
  std::shared_ptr<float[]> leaf(new float[kLeafValues]);
  std::fill(leaf.get(), leaf.get() + kLeafValues, background);
  backgroundLeaf_ = std::move(leaf);
  rehash(16);
}

void LeafSamples::reserve(std::size_t leaves) {
  std::size_t slots = table_.size();
  while (slots < 2 * leaves + 1) slots *= 2;
  if (slots != table_.size()) rehash(slots);
}

void LeafSamples::rehash(std::size_t slots) {
  std::vector<Entry> old(slots, Entry{kNoKey, nullptr});
  old.swap(table_);
  shift_ = 64;
  for (std::size_t n = slots; n > 1; n >>= 1) --shift_;
  const std::size_t mask = slots - 1;
  for (const Entry& e : old)
    if (e.key != kNoKey) {
      std::size_t s = slotOf(e.key);
      while (table_[s].key != kNoKey) s = (s + 1) & mask;
      table_[s] = e;
    }
}

void LeafSamples::addLeaf(int ox, int oy, int oz, const float* values) {
  if (2 * (count_ + 1) >= table_.size()) rehash(2 * table_.size());
  const std::uint64_t key = keyOf(ox, oy, oz);
  const std::size_t mask = table_.size() - 1;
  std::size_t s = slotOf(key);
  for (; table_[s].key != kNoKey; s = (s + 1) & mask)
    if (table_[s].key == key) throw std::logic_error("two leaves at one origin");
  table_[s] = {key, values};
  ++count_;
}

void LeafSamples::cornersAcrossLeaves(int i, int j, int k, Cache& cache, float v[8]) const {
  // Bit a of `crossing` is set where the cell's +1 corner lies in the next leaf along axis a.
  const int ox = i & 7, oy = j & 7, oz = k & 7;
  const int crossing = (ox == 7) | (oy == 7) << 1 | (oz == 7) << 2;
  const float* here = leafOf(i, j, k, cache) + offsetOf(i, j, k);
  // A face (29 % of all cells, against 5 % on edges and corners): four corners in this leaf,
  // four at the same offsets in the next one, whose plane on that axis is 0 instead of 7.
  switch (crossing) {
    case 1: {
      const float* across = leafOf(i + 1, j, k, cache) + offsetOf(0, j, k);
      v[0] = here[0], v[1] = across[0], v[2] = here[kY], v[3] = across[kY];
      v[4] = here[1], v[5] = across[1], v[6] = here[kY + 1], v[7] = across[kY + 1];
      return;
    }
    case 2: {
      const float* across = leafOf(i, j + 1, k, cache) + offsetOf(i, 0, k);
      v[0] = here[0], v[1] = here[kX], v[2] = across[0], v[3] = across[kX];
      v[4] = here[1], v[5] = here[kX + 1], v[6] = across[1], v[7] = across[kX + 1];
      return;
    }
    case 4: {
      const float* across = leafOf(i, j, k + 1, cache) + offsetOf(i, j, 0);
      v[0] = here[0], v[1] = here[kX], v[2] = here[kY], v[3] = here[kX + kY];
      v[4] = across[0], v[5] = across[kX], v[6] = across[kY], v[7] = across[kX + kY];
      return;
    }
    default:
      break;
  }
  // An edge or a corner: corner n reads leaf n & crossing.
  const float* leaves[8];
  for (int n = 0; n < 8; ++n)
    if ((n & ~crossing) == 0)
      leaves[n] = leafOf(i + (n & 1), j + (n >> 1 & 1), k + (n >> 2), cache);
  const int x[2] = {ox * kX, ((ox + 1) & 7) * kX}, y[2] = {oy * kY, ((oy + 1) & 7) * kY};
  const int z[2] = {oz, (oz + 1) & 7};
  for (int n = 0; n < 8; ++n) v[n] = leaves[n & crossing][x[n & 1] + y[n >> 1 & 1] + z[n >> 2]];
}

}  // namespace fieldray
