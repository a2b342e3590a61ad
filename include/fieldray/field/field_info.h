// What a data file says about its own world and values, beside the samples (docs/design.md §2
// "A file's own frame"): which physical frame its world coordinates are in, and, later, the
// field's name and units. Readers fill it; the view uses the frame to choose the default view
// (trace/view_convention.h), `info` and the image metadata name it.
#pragma once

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

inline bool isAnatomical(WorldFrame frame) {
  return frame == WorldFrame::LPS || frame == WorldFrame::RAS;
}

struct FieldInfo {
  WorldFrame frame = WorldFrame::Unknown;
};

}  // namespace fieldray
