#include "grid_to_vdb.h"

#include <openvdb/tools/Dense.h>
#include <openvdb/tools/GridTransformer.h>
#include <openvdb/tools/Interpolation.h>
#include <openvdb/tools/Prune.h>
#include <tbb/parallel_pipeline.h>

#include <cmath>
#include <limits>
#include <memory>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"

namespace fieldray::vdb {
namespace {

void normalizeInPlace(float* values, std::size_t n, double lo, double hi) {
  const double inv = hi > lo ? 1 / (hi - lo) : 0;
  for (std::size_t i = 0; i < n; ++i) values[i] = float(normalizeDensity(values[i], lo, inv));
}

}  // namespace

openvdb::math::Transform::Ptr vdbTransform(const Affine& worldFromIndex) {
  // OpenVDB's Mat4 acts on row vectors: world = index · M.
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(c, r) = worldFromIndex.linear(r, c);
    m(3, r) = worldFromIndex.offset[r];
  }
  return openvdb::math::Transform::createLinearTransform(m);
}

ConvertedGrid denseToVdb(GridField& field, const VdbConversion& options) {
  ConvertedGrid out;
  const DenseSamples& s = field.samples;
  const ValueRange range = options.range ? *options.range : field.valueRange;
  out.lo = range.lo;
  out.hi = range.hi;
  if (options.normalize) {
    normalizeInPlace(field.samples.data(), s.size(), out.lo, out.hi);
    out.lo = 0;
    out.hi = 1;
  }
  out.grid = openvdb::FloatGrid::create(0.0f);
  out.grid->setTransform(vdbTransform(field.worldFromIndex));
  const openvdb::CoordBBox box(openvdb::Coord(0, 0, 0),
                               openvdb::Coord(s.nx() - 1, s.ny() - 1, s.nz() - 1));
  openvdb::tools::Dense<const float, openvdb::tools::LayoutXYZ> dense(box, s.data());
  openvdb::tools::copyFromDense(dense, *out.grid, options.tolerance);
  openvdb::tools::prune(out.grid->tree(), options.tolerance);
  out.extent = box;
  out.denseVoxels = s.size();
  return out;
}

std::optional<ConvertedGrid> rawToVdb(const FieldDesc& raw, const VdbConversion& given) {
  // A scene's field.range counts as the range when the command line gives none (as in denseToVdb,
  // where the loader applied it).
  VdbConversion options = given;
  if (!options.range && raw.range) options.range = raw.range;
  constexpr int kDepth = 8;  // one leaf node deep: slabs never share a leaf
  double lo = INFINITY, hi = -INFINITY;
  bool finite = true;
  auto scan = [&](const float* v, std::size_t n) {
    // Branch-free so it vectorises (a profile showed the branchy loop at 12% of convert).
    float mn = INFINITY, mx = -INFINITY;
    bool allFinite = true;
    for (std::size_t i = 0; i < n; ++i) {
      const float x = v[i];
      allFinite &= std::abs(x) <= std::numeric_limits<float>::max();  // false for ±Inf and NaN
      mn = std::min(mn, x);
      mx = std::max(mx, x);
    }
    finite = finite && allFinite;
    lo = std::min(lo, double(mn));
    hi = std::max(hi, double(mx));
  };
  const std::size_t slice = std::size_t(raw.dims[0]) * raw.dims[1];
  // Normalising without a given range needs the data's range first: one read-only pass.
  if (options.normalize && !options.range) {
    RawSlabReader reader(raw, kDepth);
    std::vector<float> v;
    int z0, n;
    while (reader.next(z0, n, v)) scan(v.data(), v.size());
    if (!finite) return std::nullopt;
  }
  ConvertedGrid out;
  out.grid = openvdb::FloatGrid::create(0.0f);
  const double nlo = options.range ? options.range->lo : lo,
               nhi = options.range ? options.range->hi : hi;
  const bool scanning = !options.normalize || !options.range;
  // A three-stage pipeline, so reading overlaps building: read a slab and scan its range
  // (serial), copy it into a tree of its own (parallel), merge that tree into the grid
  // (serial; it moves leaves, no copy). Slabs are one leaf deep, so no two share a leaf; at
  // most kSlabs slabs are in flight, which bounds the memory beyond the grid.
  constexpr std::size_t kSlabs = 3;
  struct Slab {
    int z0 = 0, n = 0;
    std::vector<float> values;
    openvdb::FloatTree::Ptr tree;
  };
  RawSlabReader reader(raw, kDepth);
  tbb::parallel_pipeline(
      kSlabs, tbb::make_filter<void, std::shared_ptr<Slab>>(
                  tbb::filter_mode::serial_in_order,
                  [&](tbb::flow_control& fc) -> std::shared_ptr<Slab> {
                    auto slab = std::make_shared<Slab>();
                    if (!finite || !reader.next(slab->z0, slab->n, slab->values)) {
                      fc.stop();
                      return nullptr;
                    }
                    if (scanning) scan(slab->values.data(), slab->values.size());
                    return slab;
                  }) &
                  tbb::make_filter<std::shared_ptr<Slab>, std::shared_ptr<Slab>>(
                      tbb::filter_mode::parallel,
                      [&](std::shared_ptr<Slab> slab) {
                        if (options.normalize)
                          normalizeInPlace(slab->values.data(), slab->values.size(), nlo, nhi);
                        const openvdb::CoordBBox box(
                            openvdb::Coord(0, 0, slab->z0),
                            openvdb::Coord(int(raw.dims[0]) - 1, int(raw.dims[1]) - 1,
                                           slab->z0 + slab->n - 1));
                        openvdb::tools::Dense<const float, openvdb::tools::LayoutXYZ> dense(
                            box, slab->values.data());
                        slab->tree = std::make_shared<openvdb::FloatTree>(0.0f);
                        openvdb::tools::copyFromDense(dense, *slab->tree, options.tolerance);
                        std::vector<float>().swap(slab->values);
                        return slab;
                      }) &
                  tbb::make_filter<std::shared_ptr<Slab>, void>(
                      tbb::filter_mode::serial_out_of_order, [&](std::shared_ptr<Slab> slab) {
                        out.grid->tree().merge(*slab->tree, openvdb::MERGE_ACTIVE_STATES);
                      }));
  if (!finite) return std::nullopt;
  openvdb::tools::prune(out.grid->tree(), options.tolerance);
  Affine worldFromIndex = Affine::scaleTranslate(raw.spacing, raw.origin);
  out.grid->setTransform(vdbTransform(worldFromIndex));
  out.extent = openvdb::CoordBBox(
      openvdb::Coord(0, 0, 0),
      openvdb::Coord(int(raw.dims[0]) - 1, int(raw.dims[1]) - 1, int(raw.dims[2]) - 1));
  out.lo = options.normalize ? 0 : options.range ? options.range->lo : lo;
  out.hi = options.normalize ? 1 : options.range ? options.range->hi : hi;
  out.denseVoxels = slice * std::size_t(raw.dims[2]);
  return out;
}

void resampleVdb(ConvertedGrid& converted, double h, const std::string& file) {
  const openvdb::FloatGrid& source = *converted.grid;
  // The source extent's corners in world, then the voxel centres of size h inside their box.
  openvdb::Vec3d lo(1e300), hi(-1e300);
  for (int c = 0; c < 8; ++c) {
    const openvdb::Coord& a = converted.extent.min();
    const openvdb::Coord& b = converted.extent.max();
    const openvdb::Vec3d corner(c & 1 ? b.x() : a.x(), c & 2 ? b.y() : a.y(),
                                c & 4 ? b.z() : a.z());
    const openvdb::Vec3d w = source.transform().indexToWorld(corner);
    lo = openvdb::math::minComponent(lo, w);
    hi = openvdb::math::maxComponent(hi, w);
  }
  const openvdb::Coord cmin(int(std::ceil(lo.x() / h - 1e-9)), int(std::ceil(lo.y() / h - 1e-9)),
                            int(std::ceil(lo.z() / h - 1e-9)));
  const openvdb::Coord cmax(int(std::floor(hi.x() / h + 1e-9)), int(std::floor(hi.y() / h + 1e-9)),
                            int(std::floor(hi.z() / h + 1e-9)));
  const openvdb::CoordBBox extent(cmin, cmax);
  if (extent.empty() ||
      double(extent.dim().x()) * extent.dim().y() * extent.dim().z() > kMaxGridSamples)
    throw InputError(
        file, "",
        "--voxel-size " + std::to_string(h) + " gives " +
            (extent.empty()
                 ? std::string("no voxel inside the extent")
                 : "more than " + std::to_string(std::uint64_t(kMaxGridSamples)) + " voxels"));
  auto target = openvdb::FloatGrid::create(0.0f);
  target->setTransform(openvdb::math::Transform::createLinearTransform(h));
  openvdb::tools::resampleToMatch<openvdb::tools::BoxSampler>(source, *target);
  converted.grid = target;
  converted.extent = extent;
  converted.denseVoxels = std::size_t(converted.extent.volume());
}

}  // namespace fieldray::vdb
