#include "fieldray/util/module_status.h"

#include <stdexcept>

namespace fieldray {

void throwIfFailed(const ModuleStatus& status) {
  switch (status.kind) {
    case ModuleStatus::Kind::Ok:
      return;
    case ModuleStatus::Kind::Input:
      throw InputError(status.file, status.jsonPath, status.message);
    case ModuleStatus::Kind::OutOfMemory:
      throw std::bad_alloc();
    case ModuleStatus::Kind::Internal:
      throw std::runtime_error(status.message);
  }
}

}  // namespace fieldray
