// What a data file says about its own world and values, beside the samples (docs/design.md §2
// "A file's own frame"): which physical frame its world coordinates are in, and the field's
// name and units, which the legend's caption and the image metadata carry. Readers fill it; the
// view uses the frame to choose the default view (trace/view_convention.h), `info` and the image
// metadata name it.
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>

namespace fieldray {

/// The frame the world coordinates of a file are written in.
enum class WorldFrame {
  Unknown,    ///< no convention stated: +y up (OpenVDB, Houdini, plain arrays)
  LPS,        ///< patient frame, millimetres: +x left, +y posterior, +z superior (DICOM, ITK)
  RAS,        ///< patient frame, millimetres: +x right, +y anterior, +z superior (NIfTI)
  ZUp,        ///< +z up (Blender's Mantaflow caches)
  DepthDown,  ///< +z is time or depth, drawn downwards (seismic)
};

/// The frame's name as `info`, the metadata and design.md write it.
inline const char* worldFrameName(WorldFrame frame) {
  switch (frame) {
    case WorldFrame::LPS:
      return "LPS";
    case WorldFrame::RAS:
      return "RAS";
    case WorldFrame::ZUp:
      return "z-up";
    case WorldFrame::DepthDown:
      return "depth-down";
    case WorldFrame::Unknown:
      break;
  }
  return "y-up";
}

/// Every frame, in the order the scene's `field.frame` lists them.
inline constexpr WorldFrame kWorldFrames[] = {
    WorldFrame::Unknown, WorldFrame::ZUp, WorldFrame::DepthDown, WorldFrame::LPS, WorldFrame::RAS};

/// The frame worldFrameName gives `name`, or none.
inline std::optional<WorldFrame> worldFrameNamed(const std::string& name) {
  for (WorldFrame f : kWorldFrames)
    if (name == worldFrameName(f)) return f;
  return std::nullopt;
}

inline bool isAnatomical(WorldFrame frame) {
  return frame == WorldFrame::LPS || frame == WorldFrame::RAS;
}

struct FieldInfo {
  WorldFrame frame = WorldFrame::Unknown;
  std::string name;   ///< the grid's or array's name, or the file's label ("" when none)
  std::string units;  ///< of the values, where the file gives them ("HU", "psi")
  /// The file's space is left-handed (NRRD 3D-left-handed): drawn as it is by a right-handed
  /// camera it is its mirror image, so views of it mirror their x (CameraDesc::mirrored).
  bool leftHanded = false;
  std::string spaceNote;        ///< what info says of the file's space beside the frame
  bool magnitude = false;       ///< the values are |raw| (field.value abs, or auto on an amplitude)
  std::uint64_t nonFinite = 0;  ///< samples read as NaN or ±inf (replaced by finite extremes)
  /// The finite min and max of the values as read, before field.value (lo > hi: none).
  double finiteLo = 1, finiteHi = 0;
};

/// Whether values over [lo, hi] are a signed amplitude, whose two signs mean the same thing
/// (seismic, a potential, a velocity component), so that a quick look shows the magnitude:
/// both signs, the smaller side at least a tenth of the larger. Not an offset scale, whose
/// negatives are just low (Hounsfield units: air is −1000, attenuation is never negative),
/// nor a scan's few negative interpolation overshoots.
inline bool signedAmplitude(double lo, double hi, const FieldInfo& info) {
  if (!(lo < 0 && hi > 0) || info.units == "HU") return false;
  return std::min(-lo, hi) >= 0.1 * std::max(-lo, hi);
}

/// A name as solvers write it, its units in trailing brackets ("Equivalent (von-Mises) Stress
/// (psi)", "pressure [Pa]"): the name before them, the units inside. Control characters are
/// dropped (a name goes into captions and metadata), and the name is cut at 120 characters.
inline FieldInfo fieldInfoFromName(std::string name) {
  std::string clean;
  for (char c : name)
    if (static_cast<unsigned char>(c) >= 0x20 && c != 0x7f) clean += c;
  while (!clean.empty() && clean.back() == ' ') clean.pop_back();
  if (clean.size() > 120) clean.resize(120);
  FieldInfo info;
  info.name = clean;
  if (clean.size() > 2 && (clean.back() == ')' || clean.back() == ']')) {
    const char open = clean.back() == ')' ? '(' : '[';
    const auto at = clean.rfind(open);
    if (at != std::string::npos && at > 0 && at + 2 < clean.size()) {
      info.units = clean.substr(at + 1, clean.size() - at - 2);
      info.name = clean.substr(0, at);
      while (!info.name.empty() && info.name.back() == ' ') info.name.pop_back();
    }
  }
  return info;
}

}  // namespace fieldray
