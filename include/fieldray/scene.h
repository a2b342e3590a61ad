// Scene: what the renderer needs, built from a SceneDesc (opens the data files). The field is
// a closed set of concrete types held in a variant, so the render loop dispatches once per
// tile and runs code specialised for that field (no virtual call per sample).
#pragma once

#include <memory>
#include <variant>

#include "fieldray/boundary_scene.h"
#include "fieldray/charges_field.h"
#include "fieldray/grid_field.h"
#include "fieldray/phase_function.h"
#include "fieldray/scene_desc.h"
#include "fieldray/tet_mesh_field.h"

namespace fieldray {

using Field = std::variant<GridField, ChargesField, TetMeshField>;

/// How a bounding mesh's surface is drawn (issue #3); indexed by BoundaryScene mesh id.
struct SurfaceStyle {
  bool draw = false;
  double opacity = 0;
  Vec3d color{0, 0, 0};
};

/// A cross-section plane in the fitted world (unit normal).
struct FittedPlane {
  Vec3d point, normal;
};

struct Scene {
  SceneDesc desc;
  Field field;
  std::unique_ptr<BoundaryScene> boundary;  ///< mesh 0: the extent; then the bounding meshes
  std::vector<SurfaceStyle> surfaces;       ///< per boundary mesh
  bool drawsSurfaces = false;
  std::vector<std::string> warnings;  ///< for the user (main prints them)
  CameraDesc camera;                  ///< as given, or framing the extent
  PhaseFunction phase{PhaseMode::None, {}, 0};
  std::vector<FittedPlane> slicePlanes;  ///< mode slice
  double rangeLo = 0, rangeHi = 1;       ///< the field's normalisation range
  double fitScale = 1;                   ///< fitted = fitScale · (world − fitCentre)
  Vec3d fitCentre{0, 0, 0};
};

std::unique_ptr<Scene> buildScene(const SceneDesc& desc);

}  // namespace fieldray
