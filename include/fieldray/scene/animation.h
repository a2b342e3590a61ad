// Animation: frame k of a scene is the scene with its keyframed values
// interpolated at k and its camera orbited by degrees·k/frames about the animation axis
// through the target. Frames are independent, so frame k is identical whether rendered alone
// (`--frames k`) or in a full run, and a render farm's job array can split the range.
#pragma once

#include <string>

#include "fieldray/scene/scene_desc.h"

namespace fieldray {

struct FrameRange {
  int first = 0, last = 0;  ///< inclusive
};

/// "A:B", "A" or empty (all frames); throws InputError for anything else or out of range.
FrameRange parseFrameRange(const std::string& text, int frames);

/// The value of a key at `frame`: linear between key frames, held beyond the ends.
nlohmann::json interpolateKey(const AnimationDesc::Key& key, double frame);

/// The scene of frame k: keys applied to `json`, then parsed, with the frame's orbit angle and,
/// for a file sequence (`field.file` with a run of '#' or a %0Nd in its name), frame k's file.
SceneDesc frameScene(const nlohmann::json& json, const SceneDesc& desc, int frame);

/// `smoke.####.vdb` → `smoke.0007.vdb`, `f_%03d.raw` → `f_007.raw` (in the file name only);
/// any other path unchanged.
std::string sequenceFile(const std::string& path, int frame);

/// `out_####.png` → `out_0007.png`; a name without '#' gets `_####` before its extension
/// (as many digits as the frame count needs, at least 4).
std::string frameFileName(const std::string& pattern, int frame, int frames);

}  // namespace fieldray
