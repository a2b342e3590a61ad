// Private: the attributes' raw values along one ray (docs/design.md §1b), for AttributeSink.
// Each attribute is a field of its own type, so its sampler is a variant over the field
// types' samplers, visited per sample: attributes are few, and one switch per sample beside
// a trilinear read costs little (README "Performance" measures it).
#pragma once

#include <cmath>
#include <limits>
#include <type_traits>
#include <variant>
#include <vector>

#include "fieldray/trace/render_inputs.h"

namespace fieldray {

/// A tet mesh read at any point of a ray: the tet of the last point is tried first (a ray's
/// samples move through neighbouring tets), then the mesh's locator. NaN outside every tet.
class MeshPointSampler {
 public:
  MeshPointSampler(const TetMeshField& mesh, const WorldRay& ray)
      : mesh_(&mesh), o_(ray.eye()), d_(ray.dir()) {}
  double value(double t) const {
    const Vec3d x = o_ + d_ * t;
    if (last_ < 0 || !contains(last_, x)) last_ = mesh_->locatePoint(x);
    return last_ >= 0 ? mesh_->valueIn(last_, x) : std::numeric_limits<double>::quiet_NaN();
  }

 private:
  bool contains(std::int32_t k, const Vec3d& x) const {
    const TetMeshField::Tet& tet = mesh_->tets[k];
    for (int i = 0; i < 4; ++i)
      if (tet.normal[i].dot(x) > tet.offset[i] + 1e-9 * (1 + std::abs(tet.offset[i]))) return false;
    return true;
  }
  const TetMeshField* mesh_;
  Vec3d o_, d_;
  mutable std::int32_t last_ = -1;
};

using AttributeRaySampler = std::variant<GridField::RaySampler, SparseGridField::RaySampler,
                                         ChargesField::RaySampler, MeshPointSampler>;

/// The values functor of AttributeSink: f_k(t) for every attribute of the scene on one ray.
class AttributeValuesAlongRay {
 public:
  explicit AttributeValuesAlongRay(const std::vector<AttributeField>& attributes)
      : attributes_(attributes) {
    samplers_.reserve(attributes.size());
  }
  int count() const { return int(attributes_.size()); }

  void setRay(const WorldRay& ray) {
    samplers_.clear();
    for (const AttributeField& a : attributes_)
      samplers_.push_back(std::visit(
          [&](const auto& field) -> AttributeRaySampler {
            if constexpr (std::is_same_v<std::decay_t<decltype(field)>, TetMeshField>)
              return MeshPointSampler(field, ray);
            else
              return field.raySampler(ray);
          },
          a.field));
  }

  void operator()(double t, double* f) const {
    for (std::size_t k = 0; k < samplers_.size(); ++k)
      f[k] = std::visit([t](const auto& s) { return double(s.value(t)); }, samplers_[k]);
  }

 private:
  const std::vector<AttributeField>& attributes_;
  std::vector<AttributeRaySampler> samplers_;
};

}  // namespace fieldray
