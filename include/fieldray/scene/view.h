// Making a view of loaded data (docs/design.md §5): the View (trace/render_inputs.h) of a
// scene's view keys — camera, image size, model, mode, lights, clip planes, colour,
// threshold, slices — resolved against the loaded data's fitted world. Cheap; one per image.
#pragma once

#include <string>
#include <vector>

#include "fieldray/scene/scene_data.h"
#include "fieldray/trace/render_inputs.h"

namespace fieldray {

/// The view keys of desc resolved against data (which must be loaded from desc's data keys).
View makeView(const SceneData& data, const SceneDesc& desc);

/// Loads desc's data and makes its view: what a single render (and most tests) need.
std::unique_ptr<Scene> buildScene(const SceneDesc& desc);

}  // namespace fieldray
