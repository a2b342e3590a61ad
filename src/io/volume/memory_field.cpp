#include "fieldray/io/volume/memory_field.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "fieldray/field/tet_mesh.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "fieldray/util/memory_budget.h"

namespace fieldray {

void checkGridSamples(double samples, const std::string& file, const std::string& jsonPath) {
  char count[32];
  std::snprintf(count, sizeof count, "%.0f", samples);
  if (!(samples <= kMaxGridSamples))
    throw InputError(file, jsonPath,
                     std::string("a grid of ") + count + " samples exceeds the limit of 1.5e9");
  checkMemoryBudget(samples * sizeof(float), std::string("a grid of ") + count + " samples", file,
                    jsonPath);
}

GridField gridFieldFromMemory(int nx, int ny, int nz, const float* samples,
                              std::shared_ptr<const void> owner, const Vec3d& spacing,
                              const Vec3d& origin, const FieldDesc& desc) {
  if (nx < 2 || ny < 2 || nz < 2)
    throw InputError(desc.file, desc.path, "a grid needs at least 2 samples along every axis");
  const double count = double(nx) * ny * nz;
  checkGridSamples(count, desc.file, desc.path);
  for (int a = 0; a < 3; ++a) {
    if (!(spacing[a] > 0) || !std::isfinite(spacing[a]))
      throw InputError(desc.file, desc.path + ".spacing", "spacings must be finite and > 0");
    if (!std::isfinite(origin[a]))
      throw InputError(desc.file, desc.path + ".origin", "the origin must be finite");
  }
  const std::size_t n = std::size_t(nx) * ny * nz;
  GridField field;
  const bool allFinite =
      std::all_of(samples, samples + n, [](float v) { return std::isfinite(v); });
  if (allFinite && desc.value == FieldDesc::Value::Raw) {  // borrowed as it is
    field.samples = DenseSamples::borrow(nx, ny, nz, samples, std::move(owner));
    double lo, hi;
    finiteMinMax(samples, n, lo, hi);
    field.valueRange = {lo, hi};
  } else {
    field.samples = DenseSamples(nx, ny, nz);
    std::memcpy(field.samples.data(), samples, n * sizeof(float));
    normalizeGridSamples(field, desc);
  }
  field.worldFromIndex = Affine::scaleTranslate(spacing, origin);
  field.extentMax = Vec3d(nx - 1, ny - 1, nz - 1);
  return field;
}

TetMeshField tetMeshFieldFromMemory(const double* points, std::size_t nodeCount,
                                    const std::int64_t* tets, std::size_t tetCount,
                                    const double* values, const FieldDesc& desc) {
  UnstructuredCells cells;
  cells.points.resize(nodeCount);
  for (std::size_t i = 0; i < nodeCount; ++i)
    cells.points[i] = Vec3d(points[3 * i], points[3 * i + 1], points[3 * i + 2]);
  cells.connectivity.assign(tets, tets + 4 * tetCount);
  cells.offsets.resize(tetCount + 1);
  for (std::size_t t = 0; t <= tetCount; ++t) cells.offsets[t] = std::int64_t(4 * t);
  constexpr std::uint8_t kVtkTetra = 10;
  cells.types.assign(tetCount, kVtkTetra);
  // Positive orientation (VTK's) by swapping two nodes; indices out of range and degenerate
  // tets are left for toTetMesh to report.
  for (std::size_t t = 0; t < tetCount; ++t) {
    std::int64_t* q = &cells.connectivity[4 * t];
    if (!std::all_of(q, q + 4,
                     [&](std::int64_t i) { return i >= 0 && std::size_t(i) < nodeCount; }))
      continue;
    const Vec3d& p0 = cells.points[q[0]];
    const double volume =
        (cells.points[q[1]] - p0).cross(cells.points[q[2]] - p0).dot(cells.points[q[3]] - p0);
    if (volume < 0) std::swap(q[2], q[3]);
  }
  cells.arrays.push_back({"values", false, std::vector<double>(values, values + nodeCount)});
  return TetMeshField::fromMesh(toTetMesh(std::move(cells), "", desc.file, desc.path), desc.file,
                                desc.path);
}

}  // namespace fieldray
