// The checks a scene description must pass to be rendered (docs/design.md §5), on the plain
// SceneDesc rather than its JSON: the parser runs them on what it made, and Session::render
// on what it is given, so a description edited after parse() (the C++ API) is held to the
// parser's limits instead of reaching Embree's assertions or a march that never ends.
#pragma once

#include "fieldray/scene/scene_desc.h"

namespace fieldray {

/// Throws InputError naming desc.file and the JSON path of the first value out of its range:
/// image size, camera (eye, target, up, fov, height, zoom), model (τ, γ, step), lights,
/// clip normals, the threshold's and slices' numbers.
void checkSceneDesc(const SceneDesc& desc);

}  // namespace fieldray
