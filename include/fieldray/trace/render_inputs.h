// What a render takes (docs/design.md §5, §6): the loaded data of a scene (SceneData: the field,
// the Embree scene of its extent and bounding meshes, the fit), immutable and shared, and one
// View of it (camera, image, model, mode, lights, clip planes, colour), cheap and per image.
// scene/scene_data.h loads the one and scene/view.h makes the other from a SceneDesc; the
// renderer (trace/render.h) sees only these.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "fieldray/color/color_desc.h"
#include "fieldray/field/charges_field.h"
#include "fieldray/field/grid_field.h"
#include "fieldray/field/tet_mesh_field.h"
#include "fieldray/math/affine.h"
#include "fieldray/math/normalization.h"
#include "fieldray/model/mode_desc.h"
#include "fieldray/model/model_desc.h"
#include "fieldray/model/phase_function.h"
#include "fieldray/trace/boundary_scene.h"
#include "fieldray/trace/camera_desc.h"

namespace fieldray {

/// Called with the fraction of pixels done, from any thread (the callee synchronises).
using ProgressFn = std::function<void(double)>;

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

/// A further field on the same rays (docs/design.md §1b): raw values, in the fitted world.
struct AttributeField {
  std::string name;
  Field field;
};

struct SceneData {
  Field field;                              ///< in the fitted world
  std::vector<AttributeField> attributes;   ///< field.attributes, in name order
  std::unique_ptr<BoundaryScene> boundary;  ///< mesh 0: the extent; then the bounding meshes
  std::vector<SurfaceStyle> surfaces;       ///< per boundary mesh
  bool drawsSurfaces = false;
  std::vector<std::string> warnings;  ///< for the user, once per load
  double fitScale = 1;                ///< fitted = fitScale · (world − fitCentre)
  Vec3d fitCentre{0, 0, 0};
  Affine fittedFromWorld;
  Vec3d extentMin, extentMax;  ///< bounding box of the extent, fitted world
  std::string key;             ///< dataKey() of the description it was loaded from
  FieldInfo info;  ///< what the field's file says of its world (field.frame overrides the frame)

  /// The data's own value range: the normalisation when the view gives no field.range.
  ValueRange valueRange() const;
};

/// A cross-section plane in the fitted world (unit normal).
struct FittedPlane {
  Vec3d point, normal;
};

struct View {
  CameraDesc camera;  ///< as given, or framing where the field is visible; orbit applied
  /// The box a framing camera framed (where the emitter is visible, or the extent); a placed
  /// camera's: the extent.
  Vec3d framedLo{0, 0, 0}, framedHi{0, 0, 0};
  ImageDesc image;
  ModelDesc model;
  double step = 1;              ///< lattice step in world units (model.step resolved)
  Normalization normalization;  ///< field.range, or the data's range
  PhaseFunction phase{PhaseMode::None, {}, 0};
  std::vector<LightDesc> lights;
  std::vector<ClipPlane> clips;  ///< fitted world: the scene's, then the slices' cuts
  Mode mode = Mode::Emitter;
  ThresholdDesc threshold;
  SliceDesc slices;
  std::vector<FittedPlane> slicePlanes;  ///< mode slice
  XrayDesc xray;
  ColorDesc color;
  std::string sceneJson;              ///< the scene as rendered, for image metadata
  std::vector<std::string> warnings;  ///< settings that make an empty image likely, for the user
};

/// Loaded data and one view of it: what a single render (and most tests) need.
struct Scene {
  std::shared_ptr<const SceneData> data;
  View view;
};

}  // namespace fieldray
