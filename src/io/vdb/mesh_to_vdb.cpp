#include "mesh_to_vdb.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <cmath>

namespace fieldray::vdb {

openvdb::FloatGrid::Ptr meshToVdb(const TetMeshField& field, double voxelSize) {
  // One grid per thread over a share of the tets, merged at the end (voxels on shared faces
  // get the same value from either tet: the field is continuous).
  tbb::enumerable_thread_specific<openvdb::FloatGrid::Ptr> partial(
      [] { return openvdb::FloatGrid::create(0.0f); });
  const auto& nodes = field.mesh.nodes;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, field.tets.size(), 512),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      auto accessor = partial.local()->getAccessor();
                      for (std::size_t t = r.begin(); t < r.end(); ++t) {
                        const auto& ids = field.mesh.tets[t];
                        const TetMeshField::Tet& tet = field.tets[t];
                        Vec3d lo = nodes[ids[0]], hi = lo;
                        for (int i = 1; i < 4; ++i)
                          for (int a = 0; a < 3; ++a) {
                            lo[a] = std::min(lo[a], nodes[ids[i]][a]);
                            hi[a] = std::max(hi[a], nodes[ids[i]][a]);
                          }
                        const double size = (hi - lo).length();
                        int b0[3], b1[3];
                        for (int a = 0; a < 3; ++a) {
                          b0[a] = int(std::ceil(lo[a] / voxelSize - 1e-9));
                          b1[a] = int(std::floor(hi[a] / voxelSize + 1e-9));
                        }
                        for (int k = b0[2]; k <= b1[2]; ++k)
                          for (int j = b0[1]; j <= b1[1]; ++j)
                            for (int i = b0[0]; i <= b1[0]; ++i) {
                              const Vec3d x = Vec3d(i, j, k) * voxelSize;
                              bool inside = true;
                              for (int f = 0; f < 4 && inside; ++f)
                                inside = tet.offset[f] - tet.normal[f].dot(x) >=
                                         -1e-9 * size * tet.normal[f].length();
                              if (inside)
                                accessor.setValue(openvdb::Coord(i, j, k),
                                                  float(field.valueIn(std::int32_t(t), x)));
                            }
                      }
                    });
  auto grid = openvdb::FloatGrid::create(0.0f);
  for (auto& g : partial) grid->tree().merge(g->tree(), openvdb::MERGE_ACTIVE_STATES);
  grid->setTransform(openvdb::math::Transform::createLinearTransform(voxelSize));
  return grid;
}

}  // namespace fieldray::vdb
