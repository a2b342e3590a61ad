// SceneDesc: the plain-data description of a scene, as parsed from JSON (docs/design.md §5),
// assembled from the descriptions each layer owns (io/field_desc.h, trace/camera_desc.h,
// model/model_desc.h, color/color_desc.h, model/mode_desc.h). Nothing here opens a data file;
// scene/scene_data and scene/view turn it into the loaded data and a view.
// Every user-facing value keeps the JSON path it came from, so build-time errors can name it.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fieldray/color/color_desc.h"
#include "fieldray/io/field_desc.h"
#include "fieldray/math/geometry.h"
#include "fieldray/model/mode_desc.h"
#include "fieldray/model/model_desc.h"
#include "fieldray/trace/camera_desc.h"

namespace fieldray {

enum class Fit { Unit, None };

/// The space a position is given in (docs/design.md §2): the field's own data coordinates
/// (the default for clip planes and bounding meshes), or the fitted world the camera lives in.
enum class Space { Data, Fitted };

/// A closed triangle mesh bounding S, in the field's own world coordinates.
struct BoundDesc {
  std::string path;    ///< JSON path of the entry, for errors
  std::string file;    ///< resolved
  bool inside = true;  ///< S keeps the inside (true) or the outside (false)
  /// world ← mesh file coordinates: p' = linear · p + offset (scale, then rotate, then translate)
  std::array<double, 9> linear{1, 0, 0, 0, 1, 0, 0, 0, 1};
  Vec3d offset{0, 0, 0};
  Space space = Space::Data;  ///< the space the transformed mesh is in
  bool drawSurface = false;
  double surfaceOpacity = 0.15;
  Vec3d surfaceColor{0.8, 0.8, 0.8};
};

/// A cut-away plane: removes the half-space the normal points into.
struct ClipDesc {
  Vec3d point{0, 0, 0}, normal{0, 0, 1};
  Space space = Space::Data;
};

/// Animation: frames, an orbit of the camera about an axis through its target, and linear
/// keyframes for numeric scene values.
struct AnimationDesc {
  int frames = 0;  ///< 0: no animation
  Vec3d axis{0, 1, 0};
  double degrees = 0;
  struct Key {
    std::string path;                                       ///< dotted scene path, as --set
    std::vector<std::pair<double, nlohmann::json>> points;  ///< (frame, value), frames ascending
  };
  std::vector<Key> keys;
  /// `ranges`: "animation" resolves the colour mapping once over the whole animation
  /// (session/animation_look.h); "frame" lets every frame resolve its own.
  bool fixedRanges = true;
};

struct SceneDesc {
  std::string file;       ///< the scene file, for error messages
  std::string folder;     ///< relative paths resolve against it
  nlohmann::json source;  ///< the scene after --set overrides (written as image metadata)
  FieldDesc field;
  std::vector<AttributeDesc> attributes;  ///< field.attributes, in name order
  Fit fit = Fit::Unit;
  CameraDesc camera;
  ImageDesc image;
  ModelDesc model;
  std::vector<LightDesc> lights;
  std::vector<BoundDesc> bounds;
  std::vector<ClipDesc> clips;
  Mode mode = Mode::Emitter;
  ThresholdDesc threshold;
  SliceDesc slices;
  XrayDesc xray;
  AnimationDesc animation;
  double orbitDegrees = 0;  ///< this frame's rotation of the camera about animation.axis
  ColorDesc color;
  std::string output;  ///< resolved; may be empty
};

}  // namespace fieldray
