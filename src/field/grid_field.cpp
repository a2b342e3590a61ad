#include "fieldray/field/grid_field.h"

#include <algorithm>

namespace fieldray {

template <class Samples>
void LatticeField<Samples>::finalize() {
  indexFromWorld = worldFromIndex.inverse();
  // ∇_world v = (∂idx/∂world)^T ∇_idx v
  worldGradientFromIndex = indexFromWorld.linear.transpose();
  double spacing = 1e300;
  for (int a = 0; a < 3; ++a) {
    const Vec3d column(worldFromIndex.linear(0, a), worldFromIndex.linear(1, a),
                       worldFromIndex.linear(2, a));
    spacing = std::min(spacing, column.length());
  }
  minSpacing_ = spacing;
}

template <class Samples>
TriangleMesh LatticeField<Samples>::extentMesh() const {
  TriangleMesh mesh = boxMesh(extentMin, extentMax);
  for (Vec3d& v : mesh.vertices) v = worldFromIndex.apply(v);
  // A mirroring transform (negative determinant) turns the box inside out: restore outward.
  if (worldFromIndex.linear.det() < 0)
    for (auto& tri : mesh.triangles) std::swap(tri[1], tri[2]);
  return mesh;
}

template class LatticeField<DenseSamples>;
template class LatticeField<LeafSamples>;

}  // namespace fieldray
