#include "fieldray/util/error.h"

namespace fieldray {
namespace {
std::string formatError(const std::string& file, const std::string& path, const std::string& msg) {
  std::string out;
  if (!file.empty()) out += file + ": ";
  if (!path.empty()) out += path + ": ";
  return out + msg;
}
}  // namespace

InputError::InputError(std::string file, std::string jsonPath, const std::string& message)
    : std::runtime_error(formatError(file, jsonPath, message)),
      file_(std::move(file)),
      jsonPath_(std::move(jsonPath)),
      message_(message) {}

}  // namespace fieldray
