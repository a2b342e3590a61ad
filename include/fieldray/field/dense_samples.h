// A dense, vertex-centred lattice of float samples in local index space, x fastest, with
// trilinear interpolation (and its exact gradient). Sampling clamps positions to the lattice,
// so a position a rounding error outside the extent reads the boundary value.
// The samples are owned (readers fill them through data()) or borrowed read-only from memory
// someone else keeps alive (a numpy array handed over by the Python module, docs/design.md §10),
// so a caller's volume is rendered without a copy.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "fieldray/math/geometry.h"

namespace fieldray {

class DenseSamples {
 public:
  DenseSamples() = default;
  /// Every dimension >= 2.
  DenseSamples(int nx, int ny, int nz, float fill = 0);
  /// Borrows nx·ny·nz samples, x fastest, that `owner` keeps alive; they are never written.
  static DenseSamples borrow(int nx, int ny, int nz, const float* values,
                             std::shared_ptr<const void> owner);

  DenseSamples(const DenseSamples& other) { *this = other; }
  DenseSamples& operator=(const DenseSamples& other);
  DenseSamples(DenseSamples&&) noexcept = default;  // a moved vector keeps its buffer
  DenseSamples& operator=(DenseSamples&&) noexcept = default;

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  std::size_t size() const { return sliceSize_ * std::size_t(nz_); }
  bool borrowed() const { return owner_ != nullptr; }
  /// Writable samples; only for owned samples (std::logic_error when borrowed).
  float* data();
  const float* data() const { return values_; }
  /// A window of a larger lattice (docs/design.md §12): local sample (0, 0, 0) is the larger
  /// lattice's sample `first` along each axis, and sample() takes the larger lattice's index
  /// positions, so positions (and the interpolation weights) are those of the whole lattice
  /// exactly; outside the window they clamp to its edge. at() stays local.
  void setFirstIndex(const std::array<int, 3>& first) { first_ = first; }
  const std::array<int, 3>& firstIndex() const { return first_; }
  float& at(int i, int j, int k) { return data()[index(i, j, k)]; }
  float at(int i, int j, int k) const { return values_[index(i, j, k)]; }

  /// Nothing to remember between lookups (the sparse samples' Cache has).
  struct Cache {};
  double sample(const Vec3d& p, Cache&) const { return sample(p); }
  double sample(const Vec3d& p, Vec3d& gradient, Cache&) const { return sample(p, gradient); }

  /// Trilinear interpolation at local index position p.
  double sample(const Vec3d& p) const {
    Cell c = locate(p);
    const float* v = values_ + c.base;
    // Differences in double: two finite floats of opposite sign near 3.4e38 overflow a float
    // difference (an attribute's ±2e38 neighbours gave inf, then no value at all).
    const double x00 = v[0] + c.fx * (double(v[1]) - v[0]);
    const double x10 = v[nx_] + c.fx * (double(v[nx_ + 1]) - v[nx_]);
    const double x01 = v[sliceSize_] + c.fx * (double(v[sliceSize_ + 1]) - v[sliceSize_]);
    const double x11 =
        v[sliceSize_ + nx_] + c.fx * (double(v[sliceSize_ + nx_ + 1]) - v[sliceSize_ + nx_]);
    const double y0 = x00 + c.fy * (x10 - x00), y1 = x01 + c.fy * (x11 - x01);
    return y0 + c.fz * (y1 - y0);
  }

  /// Trilinear value and its gradient with respect to the local index position.
  double sample(const Vec3d& p, Vec3d& gradient) const {
    Cell c = locate(p);
    const float* v = values_ + c.base;
    const double c000 = v[0], c100 = v[1], c010 = v[nx_], c110 = v[nx_ + 1];
    const double c001 = v[sliceSize_], c101 = v[sliceSize_ + 1];
    const double c011 = v[sliceSize_ + nx_], c111 = v[sliceSize_ + nx_ + 1];
    const double x00 = c000 + c.fx * (c100 - c000), x10 = c010 + c.fx * (c110 - c010);
    const double x01 = c001 + c.fx * (c101 - c001), x11 = c011 + c.fx * (c111 - c011);
    const double y0 = x00 + c.fy * (x10 - x00), y1 = x01 + c.fy * (x11 - x01);
    const double dx0 = (c100 - c000) + c.fy * ((c110 - c010) - (c100 - c000));
    const double dx1 = (c101 - c001) + c.fy * ((c111 - c011) - (c101 - c001));
    gradient =
        Vec3d(dx0 + c.fz * (dx1 - dx0), (x10 - x00) + c.fz * ((x11 - x01) - (x10 - x00)), y1 - y0);
    return y0 + c.fz * (y1 - y0);
  }

 private:
  struct Cell {
    std::size_t base;
    double fx, fy, fz;
  };
  /// Cell i of position x on an axis of n samples starting at sample lo, and the fraction
  /// f = x − i (both in the whole lattice's index; lo = 0 but for windows).
  static void axis(double x, int lo, int n, int& i, double& f) {
    const double last = lo + n - 1;
    x = x > lo ? (x < last ? x : last) : lo;
    i = int(x);
    if (i > lo + n - 2) i = lo + n - 2;
    f = x - i;
    i -= lo;
  }
  Cell locate(const Vec3d& p) const {
    int i, j, k;
    Cell c;
    axis(p.x(), first_[0], nx_, i, c.fx);
    axis(p.y(), first_[1], ny_, j, c.fy);
    axis(p.z(), first_[2], nz_, k, c.fz);
    c.base = index(i, j, k);
    return c;
  }
  std::size_t index(int i, int j, int k) const { return (std::size_t(k) * ny_ + j) * nx_ + i; }

  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::array<int, 3> first_{0, 0, 0};
  std::size_t sliceSize_ = 0;
  std::vector<float> owned_;
  std::shared_ptr<const void> owner_;  ///< keeps borrowed samples alive; null when owned
  const float* values_ = nullptr;      ///< owned_.data() or the borrowed samples
};

}  // namespace fieldray
