// What a call into one of fieldray's modules did (util/plugin_module.h). A module links its own
// hidden copy of the core code it uses, so no exception crosses back: each call returns a
// ModuleStatus, made by `guardedCall` on the module's side and turned back into the core's own
// error by `throwIfFailed` on the core's.
#pragma once

#include <exception>
#include <new>
#include <string>

#include "fieldray/util/error.h"

namespace fieldray {

/// Nothing failed (`Ok`), an InputError (file, JSON path, message), std::bad_alloc, or another
/// failure (`Internal`: message only).
struct ModuleStatus {
  enum class Kind { Ok, Input, OutOfMemory, Internal };
  Kind kind = Kind::Ok;
  std::string file, jsonPath, message;
  bool ok() const { return kind == Kind::Ok; }
};

/// Rethrows a failed status as InputError, std::bad_alloc or std::runtime_error.
void throwIfFailed(const ModuleStatus& status);

/// The module's side: runs body() and returns what it threw as a status.
template <class F>
ModuleStatus guardedCall(F&& body) noexcept {
  ModuleStatus status;
  try {
    body();
  } catch (const InputError& e) {
    status.kind = ModuleStatus::Kind::Input;
    status.file = e.file();
    status.jsonPath = e.jsonPath();
    status.message = e.message();
  } catch (const std::bad_alloc&) {
    status.kind = ModuleStatus::Kind::OutOfMemory;
  } catch (const std::exception& e) {
    status.kind = ModuleStatus::Kind::Internal;
    status.message = e.what();
  } catch (...) {
    status.kind = ModuleStatus::Kind::Internal;
    status.message = "unknown exception in a fieldray module";
  }
  return status;
}

}  // namespace fieldray
