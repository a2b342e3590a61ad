// One rendered image of a scene description through a session (its cache of the loaded
// data: the frames of an animation and the tiles of a sweep load their data once, and again
// only when a data-bearing key changes), with the command line's messages. Shared by
// `render` and `sweep`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "fieldray/session/session.h"

namespace fieldray::cli {

/// Loads (or reuses) the data of desc through the session and renders its view; warnings,
/// progress and --stats on stderr.
Rendering renderReporting(Session& session, const SceneDesc& desc, const RenderOptions& options);

}  // namespace fieldray::cli
