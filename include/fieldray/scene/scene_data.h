// The loaded part of a scene (docs/design.md §5): the field, the Embree scene of the extent
// and bounding meshes, and the fit, built once from a scene's data-bearing keys (`field` but
// its `range`, `fit`, `bounds`) and immutable afterwards, so any number of views (animation
// frames, sweep tiles, a viewer's requests, Python calls) render from one load.
#pragma once

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "fieldray/field/charges_field.h"
#include "fieldray/field/grid_field.h"
#include "fieldray/field/tet_mesh_field.h"
#include "fieldray/math/affine.h"
#include "fieldray/scene/scene_desc.h"
#include "fieldray/trace/boundary_scene.h"

namespace fieldray {

/// The closed set of field types; the tile loop dispatches on it once per tile.
using Field = std::variant<GridField, SparseGridField, ChargesField, TetMeshField>;
FIELDRAY_CHECK_FIELD(GridField);
FIELDRAY_CHECK_FIELD(SparseGridField);
FIELDRAY_CHECK_FIELD(ChargesField);
FIELDRAY_CHECK_FIELD(TetMeshField);

/// How a bounding mesh's surface is drawn; indexed by BoundaryScene mesh id.
struct SurfaceStyle {
  bool draw = false;
  double opacity = 0;
  Vec3d color{0, 0, 0};
};

struct SceneData {
  Field field;                              ///< in the fitted world
  std::unique_ptr<BoundaryScene> boundary;  ///< mesh 0: the extent; then the bounding meshes
  std::vector<SurfaceStyle> surfaces;       ///< per boundary mesh
  bool drawsSurfaces = false;
  std::vector<std::string> warnings;  ///< for the user, once per load
  double fitScale = 1;                ///< fitted = fitScale · (world − fitCentre)
  Vec3d fitCentre{0, 0, 0};
  Affine fittedFromWorld;
  Vec3d extentMin, extentMax;  ///< bounding box of the extent, fitted world
  std::string key;             ///< dataKey() of the description it was loaded from

  /// The data's own value range: the normalisation when the view gives no field.range.
  ValueRange valueRange() const;
};

/// The field of desc read from its files, in its data's own world (not yet fitted).
Field loadField(const FieldDesc& desc);

/// Opens the data files of desc and builds the loaded part.
std::shared_ptr<const SceneData> loadSceneData(const SceneDesc& desc);

/// The loaded part of desc around a field that is already in memory (in its data's own world,
/// not yet fitted): the Python module's arrays. desc.field only names it in errors.
std::shared_ptr<const SceneData> buildSceneData(const SceneDesc& desc, Field field);

/// The keys of the `field` block that are view keys: they change ρ, not the loaded data.
inline constexpr const char* kFieldViewKeys[] = {"range", "transfer"};

/// The data-bearing keys of a parsed scene as one string (the scene folder, `field` without
/// its view keys, `fit`, `bounds`); two descriptions with equal keys share a load. Empty when the
/// description carries no source JSON (never shared).
std::string dataKey(const SceneDesc& desc);

}  // namespace fieldray
