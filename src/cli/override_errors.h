// An error about a key that `--set` gave names the assignment: the scene file is where the
// error is reported, but the user typed the key on the command line (`--set model.tua=2` said
// only "smoke.json: model.tua: unknown key", issue #28).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fieldray/util/error.h"

namespace fieldray::cli {

/// The assignment among `overrides` (KEY=VALUE) whose key is `jsonPath`, lies within it or
/// holds it (model.tua, camera.eye[1], field); "" if none.
inline std::string overrideOf(const std::vector<std::string>& overrides,
                              const std::string& jsonPath) {
  const auto within = [](const std::string& inner, const std::string& outer) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
           (inner[outer.size()] == '.' || inner[outer.size()] == '[');
  };
  for (const std::string& assignment : overrides) {
    const std::string key = assignment.substr(0, assignment.find('='));
    if (!jsonPath.empty() && (key == jsonPath || within(jsonPath, key) || within(key, jsonPath)))
      return assignment;
  }
  return "";
}

/// Runs body; an InputError at a key that `--set` gave says so.
template <class Body>
auto noteOverrides(const std::vector<std::string>& overrides, Body&& body) -> decltype(body()) {
  try {
    return std::forward<Body>(body)();
  } catch (const InputError& e) {
    const std::string assignment = overrideOf(overrides, e.jsonPath());
    if (assignment.empty()) throw;
    throw InputError(e.file(), e.jsonPath(), e.message() + " (from --set " + assignment + ")");
  }
}

}  // namespace fieldray::cli
