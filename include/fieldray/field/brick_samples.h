// Sparse samples of a VDB grid: one brick of 9×9×9 floats per leaf (8³ voxels) of the grid's
// dilated topology — the leaf's voxels plus a one-voxel apron on its +x, +y, +z sides — so
// that every trilinear cell whose lower corner lies in the leaf reads all eight corners from
// one brick, with the same branch-light arithmetic as DenseSamples. Memory is 2916 bytes per
// leaf, in proportion to the active voxels whatever the grid's extent.
//
// A cell whose lower-corner leaf has no brick lies outside the topology dilated by one voxel,
// so all its corners hold the background and it reads as the background, exactly. Positions
// are in the grid's own (VDB) index space. Lookups go through a per-ray Cache: consecutive
// samples along a ray mostly stay in one leaf, and then cost no hash lookup.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <unordered_map>
#include <vector>

#include "fieldray/math/geometry.h"

namespace fieldray {

class BrickSamples {
 public:
  static constexpr int kSide = 9;  ///< 8 voxels and the apron
  static constexpr int kValues = kSide * kSide * kSide;

  /// The last brick looked up (per ray, per thread).
  struct Cache {
    std::uint64_t key = ~std::uint64_t(0);
    const float* brick = nullptr;
  };

  BrickSamples() = default;
  explicit BrickSamples(float background) : background_(background) {}

  /// One brick per leaf origin (multiples of 8, leaf coordinates within ±2^20), in this
  /// order; the values are left for the caller to fill through brick(index), every one of
  /// them (they are not initialised: the filling threads touch their pages first).
  void allocate(const std::vector<std::array<int, 3>>& leafOrigins);
  /// The kValues floats of a brick, x fastest.
  float* brick(std::size_t index) { return values_.get() + index * kValues; }
  /// Every value of every brick (for replacing non-finite samples).
  float* data() { return values_.get(); }
  std::size_t size() const { return count_ * kValues; }

  /// Calls fn(i, j, k) with every brick's leaf origin (voxel coordinates), in no fixed order.
  template <class Fn>
  void forEachBrickOrigin(Fn&& fn) const {
    const auto field = [](std::uint64_t key, int shift) {
      const int v = int((key >> shift) & ((1u << 21) - 1));
      return (v >= (1 << 20) ? v - (1 << 21) : v) * 8;  // 21-bit two's complement
    };
    for (const auto& entry : index_)
      fn(field(entry.first, 0), field(entry.first, 21), field(entry.first, 42));
  }

  float background() const { return background_; }
  std::size_t brickCount() const { return count_; }
  /// Bytes held: the bricks and their index.
  std::size_t bytes() const {
    return size() * sizeof(float) + index_.size() * (sizeof(std::uint64_t) + 16) +
           index_.bucket_count() * sizeof(void*);
  }
  /// Whether a leaf coordinate fits the key (|leaf coordinate| < 2^20).
  static bool representable(int voxel) { return voxel >= -(1 << 23) && voxel < (1 << 23); }

  /// Trilinear interpolation at index position p.
  double sample(const Vec3d& p, Cache& cache) const {
    double fx, fy, fz;
    const float* v = locate(p, cache, fx, fy, fz);
    if (!v) return background_;
    const double x00 = v[0] + fx * (v[1] - v[0]);
    const double x10 = v[kY] + fx * (v[kY + 1] - v[kY]);
    const double x01 = v[kZ] + fx * (v[kZ + 1] - v[kZ]);
    const double x11 = v[kZ + kY] + fx * (v[kZ + kY + 1] - v[kZ + kY]);
    const double y0 = x00 + fy * (x10 - x00), y1 = x01 + fy * (x11 - x01);
    return y0 + fz * (y1 - y0);
  }

  /// Trilinear value and its gradient with respect to the index position.
  double sample(const Vec3d& p, Vec3d& gradient, Cache& cache) const {
    double fx, fy, fz;
    const float* v = locate(p, cache, fx, fy, fz);
    if (!v) {
      gradient = Vec3d(0, 0, 0);
      return background_;
    }
    const double c000 = v[0], c100 = v[1], c010 = v[kY], c110 = v[kY + 1];
    const double c001 = v[kZ], c101 = v[kZ + 1], c011 = v[kZ + kY], c111 = v[kZ + kY + 1];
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
  static constexpr int kY = kSide, kZ = kSide * kSide;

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
  const float* locate(const Vec3d& p, Cache& cache, double& fx, double& fy, double& fz) const {
    const int i = floorInt(p.x()), j = floorInt(p.y()), k = floorInt(p.z());
    fx = p.x() - i;
    fy = p.y() - j;
    fz = p.z() - k;
    const std::uint64_t key = keyOf(i, j, k);
    if (key != cache.key) {
      cache.key = key;
      const auto it = index_.find(key);
      cache.brick =
          it == index_.end() ? nullptr : values_.get() + std::size_t(it->second) * kValues;
    }
    if (!cache.brick) return nullptr;
    return cache.brick + ((k & 7) * kSide + (j & 7)) * kSide + (i & 7);
  }

  float background_ = 0;
  std::size_t count_ = 0;
  std::unique_ptr<float[]> values_;
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
};

}  // namespace fieldray
