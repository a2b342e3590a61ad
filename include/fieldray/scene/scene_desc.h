// SceneDesc: the plain-data description of a scene, as parsed from JSON (docs/design.md §5).
// Nothing here opens a data file; `build` (scene.h) turns it into a renderable Scene.
// Every user-facing value keeps the JSON path it came from, so build-time errors can name it.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "fieldray/color/named_maps.h"
#include "fieldray/math/geometry.h"

namespace fieldray {

enum class SampleType { UInt8, Int16, UInt16, Int32, Float32, Float64 };

struct PointCharge {
  Vec3d position;
  double charge = 1;
};

struct FieldDesc {
  enum class Type { Vdb, Raw, Charges, Nrrd, Vtk, Vti, Segy, Mhd, Mesh };
  enum class SegyValue { Raw, Abs, Envelope };
  Type type = Type::Charges;
  std::string path = "field";            ///< JSON path of the block, for errors
  std::string file;                      ///< resolved against the scene's folder (vdb, raw)
  std::string grid;                      ///< vdb: grid name; empty = first float grid
  std::string array;                     ///< vtk, vti, mesh: array name; empty = the first
  SegyValue segyValue = SegyValue::Raw;  ///< segy: amplitude → density
  bool denseVdb = false;                 ///< vdb: `"storage": "dense"` (default sparse bricks)
  std::optional<ValueRange> range;
  /// Knots (v, ρ) of a piecewise-linear transfer function; replaces the range when given.
  std::vector<std::pair<double, double>> transfer;
  // raw
  std::array<long long, 3> dims{0, 0, 0};
  SampleType sampleType = SampleType::Float32;
  bool bigEndian = false;
  std::uintmax_t byteOffset = 0;  ///< raw: bytes before the first sample (MetaImage .mha)
  Vec3d spacing{1, 1, 1}, origin{0, 0, 0};
  // charges
  std::vector<PointCharge> charges;
  Vec3d boxMin{-1, -1, -1}, boxMax{1, 1, 1};
};

enum class Fit { Unit, None };
enum class Projection { Perspective, Orthographic };

/// Where a framing camera looks from: `auto` faces the extent's broadest side.
enum class CameraView { Auto, Front, Back, Left, Right, Top, Bottom, Iso };

struct CameraDesc {
  bool given = false;                  ///< false: frame the extent (build chooses eye and target)
  CameraView view = CameraView::Auto;  ///< the framing camera's direction (when not given)
  Projection projection = Projection::Perspective;
  Vec3d eye{0, 0, 2}, target{0, 0, 0}, up{0, 1, 0};
  double fovDegrees = 40;  ///< perspective: vertical field of view
  double height = 1;       ///< orthographic: world height of the view
};

struct ImageDesc {
  int width = 512, height = 512;
};

enum class PhaseMode { None, Paper, Shaded };

struct LightDesc {
  Vec3d direction{0, 0, 1};  ///< unit, from the field towards the light
  double weight = 1;
};

struct ModelDesc {
  double tau = 1, gamma = 1;
  double step = 0.5;  ///< fraction of the smallest voxel spacing (analytic: longest side / 256)
  PhaseMode phase = PhaseMode::None;
  double ambient = 0.1;  ///< "shaded" only
};

/// The ray properties of docs/design.md §1 that a colour channel can be driven by.
enum class Property { M, D, I, C, A };
const char* propertyName(Property p);

struct ChannelDesc {
  enum class Source { Property, Constant };
  enum class RangeMode { Image, Fixed, Percentile };
  Source source = Source::Property;
  Property property = Property::M;
  double constant = 0;  ///< hue in degrees, saturation and value in [0, 1]
  RangeMode rangeMode = RangeMode::Image;
  ValueRange range;  ///< Fixed: property values; Percentile: percentiles in [0, 100]
  bool invert = false;
  bool logScale = false;  ///< x̂ from log x over the range (values <= 0 map to 0)
};

struct ColorDesc {
  ChannelDesc hue, saturation, value;
  NamedMap map = NamedMap::Hsv;      ///< the hue channel's colours: the hue ramp, or a table
  double hueLow = 240, hueHigh = 0;  ///< degrees for normalised 0 and 1
  Vec3d background{0, 0, 0};
  bool legend = false;  ///< draw a hue scale with the hue property's range on the image
  ColorDesc();
};

/// The space a position is given in (docs/design.md §2): the field's own data coordinates
/// (the default for clip planes and bounding meshes), or the fitted world the camera lives in.
enum class Space { Data, Fitted };

/// A closed triangle mesh bounding S (issue #3), in the field's own world coordinates.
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

enum class Mode { Emitter, Threshold, Slice, Xray };
/// The scene file's name of a mode ("emitter", "threshold", "slice", "xray").
const char* modeName(Mode mode);

/// Threshold rendering (Figure 8): the surface where v crosses `value`, or either bound of
/// a window [lo, hi] (Figure 3a). Values in the field's raw units.
struct ThresholdDesc {
  bool window = false;
  double value = 0, lo = 0, hi = 0;
  Vec3d color{0.85, 0.85, 0.85};
  bool colorByValue = false;  ///< hue of ρ at the hit instead of `color`
  double ambient = 0.15;
};

/// A cross-section plane: point and unit normal, or an axis shorthand resolved at build
/// (`at` is the fraction of the extent along the axis, in the fitted world).
struct SlicePlane {
  std::string path;
  Vec3d point{0, 0, 0}, normal{0, 0, 1};
  int axis = -1;  ///< 0, 1, 2 for x, y, z shorthands
  double at = 0.5;
};

/// Cross-section rendering (Figure 7).
struct SliceDesc {
  std::vector<SlicePlane> planes;
  bool hue = false;                 ///< colour by hue (240° → 0°) instead of grey
  std::optional<ValueRange> range;  ///< raw values mapped to 0 and 1; default the field's range
  bool emitter = false;             ///< also show the emitter in the half-space behind the planes
  double opacity = 1;               ///< of the planes over the emitter
};

struct XrayDesc {
  bool invert = false;  ///< R,G,B = A (light on dark) instead of e^(−τΛ)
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
};

struct SceneDesc {
  std::string file;       ///< the scene file, for error messages
  std::string folder;     ///< relative paths resolve against it
  nlohmann::json source;  ///< the scene after --set overrides (written as image metadata)
  FieldDesc field;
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
