// An error about a key that `--set` gave names the assignment: the scene file is where the
// error is reported, but the user typed the key on the command line (`--set model.tua=2` said
// only "smoke.json: model.tua: unknown key", issue #28).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fieldray/util/error.h"

namespace fieldray::cli {

/// The assignments among `overrides` (KEY=VALUE) that an error at `jsonPath` is about, as the
/// note names them: the one whose key is the path; else the deepest whose key holds it
/// (`--set field={...}` for field.dims); else every one within it (an error at `camera` from
/// `--set camera.eye=…` is about each camera key given). "" if none.
inline std::string overrideOf(const std::vector<std::string>& overrides,
                              const std::string& jsonPath) {
  if (jsonPath.empty()) return "";
  const auto within = [](const std::string& inner, const std::string& outer) {
    return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
           (inner[outer.size()] == '.' || inner[outer.size()] == '[');
  };
  const auto keyOf = [](const std::string& a) { return a.substr(0, a.find('=')); };
  std::string exact, holder, inside;
  for (const std::string& assignment : overrides) {
    const std::string key = keyOf(assignment);
    if (key == jsonPath) exact = assignment;  // the last: a key given twice takes its last value
    if (within(jsonPath, key) && key.size() > keyOf(holder).size()) holder = assignment;
    if (within(key, jsonPath)) inside += (inside.empty() ? "" : ", --set ") + assignment;
  }
  return !exact.empty() ? exact : !holder.empty() ? holder : inside;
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
