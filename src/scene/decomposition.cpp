#include "fieldray/scene/decomposition.h"

#include <algorithm>
#include <cmath>

#include "fieldray/scene/view.h"

namespace fieldray {
namespace {

constexpr int kBins = 4096;

/// How much data lies along the axis, bin by bin over [lo, hi].
std::vector<double> dataWeights(const SceneData& data, int axis, double lo, double hi) {
  std::vector<double> weights(kBins, 0.0);
  const auto add = [&](double x, double w) {
    const double f = (x - lo) / (hi - lo);
    weights[std::size_t(std::clamp(int(f * kBins), 0, kBins - 1))] += w;
  };
  std::visit(
      [&](const auto& field) {
        using T = std::decay_t<decltype(field)>;
        if constexpr (std::is_same_v<T, SparseGridField>) {
          field.samples.forEachLeafOrigin([&](int i, int j, int k) {
            add(field.worldFromIndex.apply(Vec3d(i + 3.5, j + 3.5, k + 3.5))[axis], 1);
          });
        } else if constexpr (std::is_same_v<T, TetMeshField>) {
          for (const auto& tet : field.mesh.tets) {
            double c = 0;
            for (std::int32_t n : tet) c += field.mesh.nodes[std::size_t(n)][axis];
            add(c / 4, 1);
          }
        } else {
          std::fill(weights.begin(), weights.end(), 1.0);  // fills the extent evenly
        }
      },
      data.field);
  return weights;
}

/// A field's fitted frame before it is loaded: its world extent, and the fit buildSceneData
/// gives that extent (docs/design.md §2).
struct Frame {
  Vec3d lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};  ///< world
  double scale = 1;
  Vec3d centre{0, 0, 0};
  void fit(const SceneDesc& desc) {
    if (desc.fit != Fit::Unit) return;
    const Vec3d size = hi - lo;
    const double longest = std::max({size.x(), size.y(), size.z()});
    scale = longest > 0 ? 1 / longest : 1;
    centre = 0.5 * (lo + hi);
  }
};

/// A raw field's frame from its header.
Frame rawFrame(const SceneDesc& desc) {
  Frame f;
  const FieldDesc& fd = desc.field;
  f.lo = fd.origin;
  f.hi = fd.origin + Vec3d(double(fd.dims[0] - 1) * fd.spacing.x(),
                           double(fd.dims[1] - 1) * fd.spacing.y(),
                           double(fd.dims[2] - 1) * fd.spacing.z());
  f.fit(desc);
  return f;
}

/// A VDB's frame: the box of its index extent in world space.
Frame vdbFrame(const SceneDesc& desc, const VdbTopology& t) {
  Frame f;
  for (int c = 0; c < 8; ++c) {
    const Vec3d index((c & 1 ? t.extentMax : t.extentMin).x(),
                      (c & 2 ? t.extentMax : t.extentMin).y(),
                      (c & 4 ? t.extentMax : t.extentMin).z());
    const Vec3d w = t.worldFromIndex.apply(index);
    for (int a = 0; a < 3; ++a)
      f.lo[a] = std::min(f.lo[a], w[a]), f.hi[a] = std::max(f.hi[a], w[a]);
  }
  f.fit(desc);
  return f;
}

}  // namespace

std::optional<LatticeSlab> latticeSlab(const SceneDesc& desc, const Affine& worldFromIndex,
                                       const int dims[3], const Vec3d& extentMin,
                                       const Vec3d& extentMax, int ranks, int rank) {
  if (ranks < 2) return std::nullopt;
  const Mat3d& L = worldFromIndex.linear;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (r != c && L(r, c) != 0) return std::nullopt;
  Frame f;
  for (int c = 0; c < 8; ++c) {
    const Vec3d w = worldFromIndex.apply(Vec3d((c & 1 ? extentMax : extentMin).x(),
                                               (c & 2 ? extentMax : extentMin).y(),
                                               (c & 4 ? extentMax : extentMin).z()));
    for (int a = 0; a < 3; ++a)
      f.lo[a] = std::min(f.lo[a], w[a]), f.hi[a] = std::max(f.hi[a], w[a]);
  }
  f.fit(desc);
  const Vec3d lo = (f.lo - f.centre) * f.scale, hi = (f.hi - f.centre) * f.scale;
  LatticeSlab out;
  Decomposition& d = out.decomposition;
  d.axis = decompositionAxis(lo, hi);
  const int a = d.axis;
  d.planes = balancedPlanes(std::vector<double>(kBins, 1.0), lo[a], hi[a], ranks);

  // The slab and its ghost (2 samples and 2 lattice steps) in index coordinates along a.
  const OwnedSlab slab = d.slab(rank);
  const double spacing = std::abs(L(a, a));
  const double minSpacing = std::min({std::abs(L(0, 0)), std::abs(L(1, 1)), std::abs(L(2, 2))});
  const double ghost = (2 + 2 * desc.model.step * minSpacing / spacing) * spacing;  // world
  const int n = dims[a];
  // World range of the slab and ghost along a, then its lattice indices (either orientation).
  const double wlo =
      slab.lo > -HUGE_VAL ? slab.lo / f.scale + f.centre[a] - ghost : f.lo[a] - ghost;
  const double whi = slab.hi < HUGE_VAL ? slab.hi / f.scale + f.centre[a] + ghost : f.hi[a] + ghost;
  const auto index = [&](double w) { return (w - worldFromIndex.offset[a]) / L(a, a); };
  const double i0 = std::min(index(wlo), index(whi)), i1 = std::max(index(wlo), index(whi));
  out.k0 = int(std::clamp(std::floor(i0), 0.0, std::max(n - 2.0, 0.0)));
  out.k1 = int(std::clamp(std::ceil(i1), out.k0 + 1.0, n - 1.0));
  return out;
}

std::optional<Decomposition> cropDenseGrid(const SceneDesc& desc, Field& field, int ranks,
                                           int rank) {
  GridField* grid = std::get_if<GridField>(&field);
  if (!grid || grid->activeSpans) return std::nullopt;
  const int full[3] = {grid->samples.nx(), grid->samples.ny(), grid->samples.nz()};
  const auto window =
      latticeSlab(desc, grid->worldFromIndex, full, grid->extentMin, grid->extentMax, ranks, rank);
  if (!window) return std::nullopt;
  const Decomposition& d = window->decomposition;
  const int a = d.axis, k0 = window->k0, k1 = window->k1;
  if (k0 == 0 && k1 == full[a] - 1) return d;

  int dims[3] = {full[0], full[1], full[2]};
  dims[a] = k1 - k0 + 1;
  DenseSamples cropped(dims[0], dims[1], dims[2]);
  const float* from = grid->samples.data();
  float* to = cropped.data();
  int shift[3] = {0, 0, 0};
  shift[a] = k0;
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i)
        *to++ = from[(std::size_t(k + shift[2]) * full[1] + std::size_t(j + shift[1])) * full[0] +
                     std::size_t(i + shift[0])];
  std::array<int, 3> first = grid->samples.firstIndex();
  first[std::size_t(a)] += k0;
  cropped.setFirstIndex(first);        // a window: the map, extent and positions stay the whole's
  grid->samples = std::move(cropped);  // the whole lattice is freed here
  return d;
}

Decomposition decomposeSparseVdb(const SceneDesc& desc, const VdbTopology& t, int ranks) {
  const Frame f = vdbFrame(desc, t);
  const Vec3d lo = (f.lo - f.centre) * f.scale, hi = (f.hi - f.centre) * f.scale;
  Decomposition d;
  d.axis = decompositionAxis(lo, hi);
  if (ranks < 2) return d;
  std::vector<double> weights(kBins, 0.0);
  const double a = lo[d.axis], b = hi[d.axis];
  for (std::size_t k = 0; k < t.leafCentres.size(); ++k) {
    const double x = (t.leafCentres[k][d.axis] - f.centre[d.axis]) * f.scale;
    const int bin = std::clamp(int((x - a) / (b - a) * kBins), 0, kBins - 1);
    weights[std::size_t(bin)] += t.leafWeights[k];
  }
  d.planes = balancedPlanes(weights, a, b, ranks);
  return d;
}

VdbClip vdbSlabClip(const SceneDesc& desc, const VdbTopology& t, const Decomposition& d, int rank) {
  const Frame f = vdbFrame(desc, t);
  const OwnedSlab slab = d.slab(rank);
  const double ghost = (8 + 3 + 2 * desc.model.step) * t.voxelSize;  // world units
  VdbClip clip;
  clip.extentMin = t.extentMin;
  clip.extentMax = t.extentMax;
  clip.worldMin = f.lo - Vec3d(t.voxelSize, t.voxelSize, t.voxelSize);
  clip.worldMax = f.hi + Vec3d(t.voxelSize, t.voxelSize, t.voxelSize);
  const int a = d.axis;
  if (slab.lo > -HUGE_VAL) clip.worldMin[a] = slab.lo / f.scale + f.centre[a] - ghost;
  if (slab.hi < HUGE_VAL) clip.worldMax[a] = slab.hi / f.scale + f.centre[a] + ghost;
  return clip;
}

std::optional<Decomposition> decomposeRawField(const SceneDesc& desc, int ranks) {
  const FieldDesc& fd = desc.field;
  if (fd.type != FieldDesc::Type::Raw || !(fd.spacing.z() > 0) || fd.dims[2] < 2)
    return std::nullopt;
  const Frame f = rawFrame(desc);
  const Vec3d lo = (f.lo - f.centre) * f.scale, hi = (f.hi - f.centre) * f.scale;
  Decomposition d;
  d.axis = decompositionAxis(lo, hi);
  if (d.axis != 2) return std::nullopt;
  d.planes = ranks > 1 ? balancedPlanes(std::vector<double>(kBins, 1.0), lo.z(), hi.z(), ranks)
                       : std::vector<double>{};
  return d;
}

std::pair<int, int> rawSlabSlices(const SceneDesc& desc, const Decomposition& d, int rank) {
  const FieldDesc& fd = desc.field;
  const Frame f = rawFrame(desc);
  const OwnedSlab slab = d.slab(rank);
  const double minSpacing = std::min({fd.spacing.x(), fd.spacing.y(), fd.spacing.z()});
  const double ghost = 2 + std::ceil(2 * desc.model.step * minSpacing / fd.spacing.z());
  const auto slice = [&](double fitted) {
    return (fitted / f.scale + f.centre.z() - fd.origin.z()) / fd.spacing.z();
  };
  const int nz = int(fd.dims[2]);
  const int k0 = slab.lo == -HUGE_VAL ? 0 : int(std::floor(slice(slab.lo) - ghost));
  const int k1 = slab.hi == HUGE_VAL ? nz - 1 : int(std::ceil(slice(slab.hi) + ghost));
  return {std::clamp(k0, 0, nz - 1), std::clamp(k1, 0, nz - 1)};
}

OwnedSlab Decomposition::slab(int rank) const {
  OwnedSlab s;
  s.normal = Vec3d(0, 0, 0);
  s.normal[axis] = 1;
  if (rank > 0) s.lo = planes[std::size_t(rank - 1)];
  if (rank < int(planes.size())) s.hi = planes[std::size_t(rank)];
  return s;
}

int decompositionAxis(const Vec3d& extentMin, const Vec3d& extentMax) {
  const Vec3d size = extentMax - extentMin;
  int axis = 2;
  for (int a : {1, 0})
    if (size[a] > size[axis]) axis = a;
  return axis;
}

std::vector<double> balancedPlanes(const std::vector<double>& weights, double lo, double hi,
                                   int ranks) {
  double total = 0;
  for (double w : weights) total += w;
  std::vector<double> planes;
  double sum = 0;
  std::size_t bin = 0;
  for (int r = 1; r < ranks; ++r) {
    const double target = total * r / ranks;
    while (bin < weights.size() && sum + weights[bin] <= target) sum += weights[bin++];
    // Inside the bin that crosses the target, linearly by its weight.
    const double f = bin < weights.size() && weights[bin] > 0 ? (target - sum) / weights[bin] : 0;
    planes.push_back(lo + (hi - lo) * (double(bin) + f) / double(weights.size()));
  }
  return planes;
}

Decomposition decompose(const SceneData& data, int ranks) {
  Decomposition d;
  d.axis = decompositionAxis(data.extentMin, data.extentMax);
  const double lo = data.extentMin[d.axis], hi = data.extentMax[d.axis];
  if (ranks > 1 && hi > lo)
    d.planes = balancedPlanes(dataWeights(data, d.axis, lo, hi), lo, hi, ranks);
  else
    d.planes.assign(std::size_t(std::max(ranks - 1, 0)), hi);
  return d;
}

}  // namespace fieldray
