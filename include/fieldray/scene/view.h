// A view of loaded data (docs/design.md §5): everything one image needs beyond the data —
// camera, image size, model, mode, lights, clip planes, colour, threshold, slices — resolved
// against the loaded data's fitted world. Cheap to make; one per image.
#pragma once

#include <string>
#include <vector>

#include "fieldray/math/normalization.h"
#include "fieldray/model/phase_function.h"
#include "fieldray/scene/scene_data.h"

namespace fieldray {

/// A cross-section plane in the fitted world (unit normal).
struct FittedPlane {
  Vec3d point, normal;
};

struct View {
  CameraDesc camera;  ///< as given, or framing the extent; orbit applied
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

/// The view keys of desc resolved against data (which must be loaded from desc's data keys).
View makeView(const SceneData& data, const SceneDesc& desc);

/// Loaded data and one view of it: what a single render (and most tests) need.
struct Scene {
  std::shared_ptr<const SceneData> data;
  View view;
};

std::unique_ptr<Scene> buildScene(const SceneDesc& desc);

}  // namespace fieldray
