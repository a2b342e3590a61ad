// Sparse samples of a VDB grid, read in place from the grid's own leaf buffers: each leaf is
// 8³ floats at offset (x&7)·64 + (y&7)·8 + (z&7) (OpenVDB's LeafNode layout), found by its
// leaf coordinate in a hash table filled once at load (open addressing, below). Nothing is copied:
// the grid stays alive through `owner` (the VDB module, which is never unloaded, holds its
// deleter), so the render's memory is the tree's own. Issue #30 measured the bricks this replaces
// (9³ copies with a +1 apron) at 40 % of the sparse cloud's load and a third of its peak memory.
//
// A voxel in no leaf reads the background exactly: the loader sets every inactive value and
// inactive tile to the background and turns active tiles into leaves first (docs/design.md §2);
// a lookup that finds no leaf returns a leaf of background values, so no read tests for one.
// Positions are in the grid's own (VDB) index space. Lookups go through a per-ray Cache of
// eight slots, one per parity of the leaf coordinates: the 2×2×2 leaves a trilinear cell can
// touch have distinct parities, so a cell on a leaf's face or corner never evicts its own
// neighbours, and consecutive samples along a ray cost no hash lookup.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "fieldray/math/geometry.h"

namespace fieldray {

class LeafSamples {
 public:
  static constexpr int kLeafSide = 8;
  static constexpr int kLeafValues = kLeafSide * kLeafSide * kLeafSide;

  /// The leaves last looked up (per ray, per thread), by the parity of their coordinates.
  struct Cache {
    struct Slot {
      std::uint64_t key = ~std::uint64_t(0);  // no leaf's: keys have 63 bits
      const float* values = nullptr;
    };
    std::array<Slot, 8> slots;
  };

  LeafSamples() : LeafSamples(0, nullptr, 0) {}
  /// `owner` keeps the leaf buffers alive; `ownerBytes` is what it holds (bytes()).
  LeafSamples(float background, std::shared_ptr<const void> owner, std::size_t ownerBytes);

  /// Room for `leaves` leaves without a rehash.
  void reserve(std::size_t leaves);
  void setOwnerBytes(std::size_t bytes) { ownerBytes_ = bytes; }
  /// The leaf at voxel origin (ox, oy, oz) (multiples of 8 within ±2^23) holds `values`, its
  /// kLeafValues floats, owned by `owner`. Throws std::logic_error on a second leaf there.
  void addLeaf(int ox, int oy, int oz, const float* values);

  /// Calls fn(i, j, k) with every leaf's origin (voxel coordinates), in no fixed order.
  template <class Fn>
  void forEachLeafOrigin(Fn&& fn) const {
    const auto field = [](std::uint64_t key, int shift) {
      const int v = int((key >> shift) & ((1u << 21) - 1));
      return (v >= (1 << 20) ? v - (1 << 21) : v) * kLeafSide;  // 21-bit two's complement
    };
    for (const Entry& entry : table_)
      if (entry.key != kNoKey) fn(field(entry.key, 0), field(entry.key, 21), field(entry.key, 42));
  }

  float background() const { return background_; }
  std::size_t leafCount() const { return count_; }
  /// Bytes held: the owner's (the tree the leaves live in), the index and the background leaf.
  std::size_t bytes() const {
    return ownerBytes_ + table_.size() * sizeof(Entry) + kLeafValues * sizeof(float);
  }
  /// Whether a voxel coordinate fits the key (|leaf coordinate| < 2^20).
  static bool representable(int voxel) { return voxel >= -(1 << 23) && voxel < (1 << 23); }

  /// Trilinear interpolation at index position p. Inlined by force, as the integrator's steps
  /// are (ray_march.h): GCC otherwise keeps it a call in the march loop, 15 % of a smoke render.
  [[gnu::always_inline]] double sample(const Vec3d& p, Cache& cache) const {
    double fx, fy, fz;
    float v[8];
    corners(p, cache, fx, fy, fz, v);
    // The dense lattice's arithmetic (dense_samples.h): double differences and weights.
    const double x00 = v[0] + fx * (double(v[1]) - v[0]);
    const double x10 = v[2] + fx * (double(v[3]) - v[2]);
    const double x01 = v[4] + fx * (double(v[5]) - v[4]);
    const double x11 = v[6] + fx * (double(v[7]) - v[6]);
    const double y0 = x00 + fy * (x10 - x00), y1 = x01 + fy * (x11 - x01);
    return y0 + fz * (y1 - y0);
  }

  /// Trilinear value and its gradient with respect to the index position.
  double sample(const Vec3d& p, Vec3d& gradient, Cache& cache) const {
    double fx, fy, fz;
    float v[8];
    corners(p, cache, fx, fy, fz, v);
    const double c000 = v[0], c100 = v[1], c010 = v[2], c110 = v[3];
    const double c001 = v[4], c101 = v[5], c011 = v[6], c111 = v[7];
    const double x00 = c000 + fx * (c100 - c000), x10 = c010 + fx * (c110 - c010);
    const double x01 = c001 + fx * (c101 - c001), x11 = c011 + fx * (c111 - c011);
    const double y0 = x00 + fy * (x10 - x00), y1 = x01 + fy * (x11 - x01);
    const double dx0 = (c100 - c000) + fy * ((c110 - c010) - (c100 - c000));
    const double dx1 = (c101 - c001) + fy * ((c111 - c011) - (c101 - c001));
    gradient =
        Vec3d(dx0 + fz * (dx1 - dx0), (x10 - x00) + fz * ((x11 - x01) - (x10 - x00)), y1 - y0);
    return y0 + fz * (y1 - y0);
  }

 private:
  static constexpr int kX = kLeafSide * kLeafSide, kY = kLeafSide;  // z is fastest

  static int floorInt(double x) {
    const int i = int(x);
    return x < i ? i - 1 : i;
  }
  static std::uint64_t keyOf(int i, int j, int k) {  // voxel coordinates → their leaf's key
    constexpr std::uint64_t mask = (1u << 21) - 1;
    return (std::uint64_t(std::uint32_t(i >> 3)) & mask) |
           ((std::uint64_t(std::uint32_t(j >> 3)) & mask) << 21) |
           ((std::uint64_t(std::uint32_t(k >> 3)) & mask) << 42);
  }
  static int offsetOf(int i, int j, int k) { return (i & 7) * kX + (j & 7) * kY + (k & 7); }

  /// The values of the leaf holding voxel (i, j, k), or the background leaf where there is none.
  [[gnu::always_inline]] const float* leafOf(int i, int j, int k, Cache& cache) const {
    const std::uint64_t key = keyOf(i, j, k);
    Cache::Slot& slot = cache.slots[((i >> 3) & 1) | ((j >> 3) & 1) << 1 | ((k >> 3) & 1) << 2];
    if (slot.key != key) {
      slot.key = key;
      slot.values = find(key);
    }
    return slot.values;
  }

  // The index: open addressing with linear probing in a power-of-two table at most half full,
  // slot = the top bits of key · 2⁶⁴/φ. std::unordered_map's lookup (a 64-bit division for the
  // bucket, then a node to chase) was a fifth of the time of the cells across leaves in a smoke
  // render; Debian's flat maps are Abseil's (a dozen more libraries for the executable to load)
  // and sparsehash's (unmaintained), so this one is written here.
  struct Entry {
    std::uint64_t key;
    const float* values;
  };
  static constexpr std::uint64_t kNoKey = ~std::uint64_t(0);
  std::size_t slotOf(std::uint64_t key) const {
    return std::size_t((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  const float* find(std::uint64_t key) const {
    const std::size_t mask = table_.size() - 1;
    for (std::size_t s = slotOf(key);; s = (s + 1) & mask) {
      const Entry& e = table_[s];
      if (e.key == key) return e.values;
      if (e.key == kNoKey) return backgroundLeaf_.get();
    }
  }
  void rehash(std::size_t slots);  // a power of two, more than twice count_

  /// The cell's fractions and its eight corners, x fastest: v[dx + 2 dy + 4 dz].
  [[gnu::always_inline]] void corners(const Vec3d& p, Cache& cache, double& fx, double& fy,
                                      double& fz, float v[8]) const {
    const int i = floorInt(p.x()), j = floorInt(p.y()), k = floorInt(p.z());
    fx = p.x() - i;
    fy = p.y() - j;
    fz = p.z() - k;
    if ((i & 7) < 7 && (j & 7) < 7 && (k & 7) < 7) {  // the cell lies in one leaf: 7³ of 8³
      const float* c = leafOf(i, j, k, cache) + offsetOf(i, j, k);
      v[0] = c[0], v[1] = c[kX], v[2] = c[kY], v[3] = c[kX + kY];
      v[4] = c[1], v[5] = c[kX + 1], v[6] = c[kY + 1], v[7] = c[kX + kY + 1];
      return;
    }
    cornersAcrossLeaves(i, j, k, cache, v);
  }
  /// corners() for a cell on a leaf's face, edge or corner (out of line: the rarer case).
  void cornersAcrossLeaves(int i, int j, int k, Cache& cache, float v[8]) const;

  float background_ = 0;
  std::shared_ptr<const void> owner_;
  std::size_t ownerBytes_ = 0;
  std::shared_ptr<const float[]> backgroundLeaf_;  ///< kLeafValues copies of the background
  std::vector<Entry> table_;                       ///< never empty: find() needs a free slot
  std::size_t count_ = 0;
  int shift_ = 64;  ///< 64 − log2(table size)
};

}  // namespace fieldray
