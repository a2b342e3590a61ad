// Loading the part of a scene its data-bearing keys decide (docs/design.md §5: `field` but its
// `range`, `fit`, `bounds`): the field, the Embree scene of the extent and bounding meshes, and
// the fit, as a SceneData (trace/render_inputs.h), built once and immutable afterwards, so any
// number of views (animation frames, sweep tiles, a viewer's requests, Python calls) render
// from one load.
#pragma once

#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "fieldray/scene/scene_desc.h"
#include "fieldray/trace/render_inputs.h"

namespace fieldray {

/// The field of desc read from its files, in its data's own world (not yet fitted).
Field loadField(const FieldDesc& desc);

/// Opens the data files of desc (the field and its attributes) and builds the loaded part.
std::shared_ptr<const SceneData> loadSceneData(const SceneDesc& desc);

/// The loaded part of desc around a field and attribute fields that are already in memory (in
/// their data's own world, not yet fitted): the Python module's arrays. `attributes` holds one
/// field per desc.attributes entry, in order; desc.field and desc.attributes name them in errors.
std::shared_ptr<const SceneData> buildSceneData(const SceneDesc& desc, Field field,
                                                std::vector<Field> attributes = {});

/// The keys of the `field` block that are view keys: they change ρ, not the loaded data.
inline constexpr const char* kFieldViewKeys[] = {"range", "transfer"};

/// The data-bearing keys of a parsed scene as one string (the scene folder, `field` without
/// its view keys, `fit`, `bounds`); two descriptions with equal keys share a load. Empty when the
/// description carries no source JSON (never shared).
std::string dataKey(const SceneDesc& desc);

}  // namespace fieldray
