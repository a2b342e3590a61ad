#include "fieldray/scene/scene_data.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "fieldray/io/mesh/mesh_io.h"
#include "fieldray/io/mesh/tet_mesh_files.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "fieldray/util/number_text.h"

namespace fieldray {

Field loadField(const FieldDesc& desc) {
  checkFieldFile(desc);
  // One extension, two datasets: a legacy VTK file may hold an unstructured grid (a mesh).
  const FieldDesc::Type type = desc.type == FieldDesc::Type::Vtk && isVtkUnstructured(desc.file)
                                   ? FieldDesc::Type::Mesh
                                   : desc.type;
  if (type == FieldDesc::Type::Mesh) return loadMeshField(desc);
  if (type == FieldDesc::Type::Charges) return makeChargesField(desc);
  if (type == FieldDesc::Type::Vdb && !desc.denseVdb) return loadSparseVdbField(desc);
  return loadGridField(desc);
}

namespace {

/// Moves a field from its data's world into the fitted world.
void fitField(Field& field, const Affine& fittedFromWorld, double scale) {
  auto fitLattice = [&](auto& grid) {
    grid.worldFromIndex = fittedFromWorld.after(grid.worldFromIndex);
    grid.finalize();
  };
  if (auto* grid = std::get_if<GridField>(&field)) {
    fitLattice(*grid);
  } else if (auto* sparse = std::get_if<SparseGridField>(&field)) {
    fitLattice(*sparse);
  } else if (auto* mesh = std::get_if<TetMeshField>(&field)) {
    mesh->finalize(fittedFromWorld);
  } else if (auto* charges = std::get_if<ChargesField>(&field)) {
    for (auto& q : charges->charges) {
      q.position = fittedFromWorld.apply(q.position);
      q.charge /= scale;  // |x − p| shrinks by the scale, v must not change
    }
    charges->boxMin = fittedFromWorld.apply(charges->boxMin);
    charges->boxMax = fittedFromWorld.apply(charges->boxMax);
  }
}

/// A grid whose index → world map is singular or not finite (a spacing of 0 or 1e308 in a
/// file) is bad input, not an internal error of the inversion.
void checkIndexMap(const Field& field, const FieldDesc& desc) {
  auto check = [&](const Affine& worldFromIndex) {
    const double det = worldFromIndex.linear.det();
    bool finite = std::isfinite(det) && det != 0;
    for (int a = 0; a < 3; ++a) finite &= std::isfinite(worldFromIndex.offset[a]);
    if (!finite)
      throw InputError(desc.file, desc.path + ".file",
                       "degenerate voxel spacing or origin (the index → world map is singular or "
                       "not finite)");
    // The fit scales every axis by one factor: axes whose voxels differ by more than this
    // leave the shortest below double precision beside the longest (1, 1e300, 1e-300).
    double shortest = HUGE_VAL, longest = 0;
    for (int a = 0; a < 3; ++a) {
      const double length = Vec3d(worldFromIndex.linear(0, a), worldFromIndex.linear(1, a),
                                  worldFromIndex.linear(2, a))
                                .length();
      shortest = std::min(shortest, length);
      longest = std::max(longest, length);
    }
    if (!(longest <= 1e9 * shortest))
      throw InputError(desc.file, desc.path + ".spacing",
                       "voxel spacings that differ by more than 1e9 times (" +
                           numberText(shortest) + " to " + numberText(longest) +
                           ") cannot share one fitted world");
  };
  if (const auto* grid = std::get_if<GridField>(&field)) check(grid->worldFromIndex);
  if (const auto* sparse = std::get_if<SparseGridField>(&field)) check(sparse->worldFromIndex);
}

}  // namespace

ValueRange SceneData::valueRange() const {
  return std::visit([](const auto& f) { return f.valueRange; }, field);
}

std::shared_ptr<const SceneData> loadSceneData(const SceneDesc& desc) {
  Field field = loadField(desc.field);
  std::vector<Field> attributes;
  for (const AttributeDesc& a : desc.attributes) attributes.push_back(loadField(a.field));
  return buildSceneData(desc, std::move(field), std::move(attributes));
}

namespace {

/// An attribute read outside its own lattice or mesh has no value there: its extent must hold
/// the density's (a VDB grid and the analytic field are defined everywhere, by the background).
void checkAttributeCovers(const Field& attribute, const AttributeDesc& desc,
                          const SceneData& data) {
  const bool bounded =
      std::holds_alternative<TetMeshField>(attribute) ||
      (std::holds_alternative<GridField>(attribute) && desc.field.type != FieldDesc::Type::Vdb);
  if (!bounded) return;
  Vec3d lo, hi;
  std::visit([&](const auto& f) { meshBounds(f.extentMesh(), lo, hi); }, attribute);
  const Vec3d size = data.extentMax - data.extentMin;
  const double tolerance = 1e-6 * std::max({size.x(), size.y(), size.z()});
  for (int a = 0; a < 3; ++a)
    if (lo[a] > data.extentMin[a] + tolerance || hi[a] < data.extentMax[a] - tolerance) {
      const double s = 1 / data.fitScale;
      auto world = [&](double fitted, int axis) {
        return numberText(fitted * s + data.fitCentre[axis]);
      };
      throw InputError(desc.field.file, desc.field.path,
                       "the attribute's extent does not cover the field's: on axis " +
                           std::to_string(a) + " it spans [" + world(lo[a], a) + ", " +
                           world(hi[a], a) + "], the field [" + world(data.extentMin[a], a) + ", " +
                           world(data.extentMax[a], a) + "] (data units)");
    }
}

}  // namespace

std::shared_ptr<const SceneData> buildSceneData(const SceneDesc& desc, Field field,
                                                std::vector<Field> attributes) {
  if (attributes.size() != desc.attributes.size())
    throw std::logic_error("buildSceneData: one field per attribute description");
  auto data = std::make_shared<SceneData>();
  data->key = dataKey(desc);
  // Loaded in the data's own world, then fitted (docs/design.md §2).
  data->field = std::move(field);
  checkIndexMap(data->field, desc.field);
  if (const auto* grid = std::get_if<GridField>(&data->field)) data->info = grid->info;
  if (const auto* sparse = std::get_if<SparseGridField>(&data->field)) data->info = sparse->info;
  if (const auto* mesh = std::get_if<TetMeshField>(&data->field)) {
    data->info = fieldInfoFromName(mesh->mesh.arrayName);
    if (mesh->mesh.magnitude) markMagnitude(data->info);
    for (const std::string& repair : mesh->mesh.repairs)
      data->warnings.push_back(desc.field.file + ": " + desc.field.path +
                               ".file: the mesh is flawed; rendered without its flaws: " + repair);
  }
  if (desc.field.frame) data->info.frame = *desc.field.frame;
  Vec3d lo, hi;
  std::visit([&](const auto& f) { meshBounds(f.extentMesh(), lo, hi); }, data->field);
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(lo[a]) || !std::isfinite(hi[a]) || !std::isfinite(hi[a] - lo[a]))
      throw InputError(desc.field.file, desc.field.path,
                       "the field's extent is not finite in world units");
  // An extent tiny beside its distance from zero (origin 1e308, spacing 1) has corners that
  // double precision cannot tell apart, so it cannot be fitted or traced.
  for (int a = 0; a < 3; ++a)
    if (!(hi[a] - lo[a] > 1e-9 * std::max(std::abs(lo[a]), std::abs(hi[a]))) &&
        !(hi[a] == lo[a] && hi[a] == 0))
      throw InputError(desc.field.file, desc.field.path + ".origin",
                       "the field's extent is too small for its distance from the origin (axis " +
                           std::to_string(a) + " spans [" + numberText(lo[a]) + ", " +
                           numberText(hi[a]) + "]): shift its origin");
  if (desc.fit == Fit::Unit) {
    const Vec3d size = hi - lo;
    const double longest = std::max({size.x(), size.y(), size.z()});
    data->fitScale = longest > 0 ? 1 / longest : 1;
    data->fitCentre = 0.5 * (lo + hi);
  }
  const double s = data->fitScale;
  data->fittedFromWorld = Affine::scaleTranslate(Vec3d(s, s, s), -data->fitCentre * s);
  fitField(data->field, data->fittedFromWorld, s);
  TriangleMesh extent;
  std::visit([&](const auto& f) { extent = f.extentMesh(); }, data->field);
  meshBounds(extent, data->extentMin, data->extentMax);
  for (std::size_t k = 0; k < attributes.size(); ++k) {
    checkIndexMap(attributes[k], desc.attributes[k].field);
    fitField(attributes[k], data->fittedFromWorld, s);
    checkAttributeCovers(attributes[k], desc.attributes[k], *data);
    data->attributes.push_back({desc.attributes[k].name, std::move(attributes[k])});
  }
  // Embree traces in single precision (its rays must stay below ~1.8e19): only `fit: none`
  // can leave coordinates this large.
  for (int a = 0; a < 3; ++a)
    if (!(std::max(std::abs(lo[a] - data->fitCentre[a]), std::abs(hi[a] - data->fitCentre[a])) *
              s <=
          1e15))
      throw InputError(desc.field.file, "fit",
                       "the field's coordinates exceed 1e15, beyond what can be traced in single "
                       "precision: use \"fit\": \"unit\"");

  data->boundary = std::make_unique<BoundaryScene>();
  data->boundary->addMesh(extent, BoundaryScene::Side::Inside);
  data->surfaces.push_back({});
  for (const BoundDesc& b : desc.bounds) {
    TriangleMesh mesh = loadTriangleMesh(b.file, b.path + ".mesh");
    Affine worldFromMesh;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) worldFromMesh.linear(r, c) = b.linear[3 * r + c];
    worldFromMesh.offset = b.offset;
    // The transform places the mesh in data coordinates (then fitted), or in the fitted world.
    const Affine fittedFromMesh =
        b.space == Space::Data ? data->fittedFromWorld.after(worldFromMesh) : worldFromMesh;
    for (Vec3d& v : mesh.vertices) v = fittedFromMesh.apply(v);
    const MeshReport report = checkClosedMesh(mesh, b.file, b.path + ".mesh");
    Vec3d meshLo, meshHi;
    meshBounds(mesh, meshLo, meshHi);
    bool overlaps = true;
    for (int a = 0; a < 3; ++a)
      overlaps &= meshLo[a] <= data->extentMax[a] && meshHi[a] >= data->extentMin[a];
    if (!overlaps && b.inside)
      data->warnings.push_back(b.file + ": " + b.path +
                               ".mesh: the mesh does not overlap the field's extent, so nothing "
                               "is inside both (bounding meshes are in the field's data "
                               "coordinates; see its transform)");
    if (report.flipped)
      data->warnings.push_back(b.file + ": " + b.path +
                               ".mesh: the mesh faces inward; flipped it outward");
    if (report.droppedDegenerate)
      data->warnings.push_back(b.file + ": " + b.path + ".mesh: dropped " +
                               std::to_string(report.droppedDegenerate) + " degenerate triangles");
    data->boundary->addMesh(mesh,
                            b.inside ? BoundaryScene::Side::Inside : BoundaryScene::Side::Outside);
    data->surfaces.push_back({b.drawSurface, b.surfaceOpacity, b.surfaceColor});
    data->drawsSurfaces |= b.drawSurface;
  }
  data->boundary->commit();
  return data;
}

std::string dataKey(const SceneDesc& desc) {
  if (!desc.source.is_object()) return "";
  nlohmann::json key = nlohmann::json::object();
  key["folder"] = desc.folder;
  for (const char* name : {"field", "fit", "bounds"})
    if (desc.source.contains(name)) key[name] = desc.source[name];
  if (key.contains("field") && key["field"].is_object())
    for (const char* viewKey : kFieldViewKeys) key["field"].erase(viewKey);
  return key.dump();
}

}  // namespace fieldray
