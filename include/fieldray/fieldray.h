// fieldray as a C++ library: the one header a program includes (README "C++"). A Session opens
// a scene file, a bare data file, a scene as JSON or a field in memory, and renders views of
// it; the rendered image holds the properties M, D, I, C, A (docs/design.md §1) as float
// channels. Link the CMake target fieldray::fieldray (find_package(fieldray CONFIG)).
#pragma once

#include "fieldray/scene/scene_desc.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/session/session.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"

namespace fieldray {

/// The library's version, "MAJOR.MINOR.PATCH" (the package's version file says the same).
const char* version();

}  // namespace fieldray
