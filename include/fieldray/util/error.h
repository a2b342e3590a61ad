// Errors that reach the user. Library code throws InputError for anything the user can fix
// (usage, scene, data file); main() maps it to exit status 2 and one line on stderr.
#pragma once

#include <stdexcept>
#include <string>

namespace fieldray {

/// Bad input: a file that cannot be read, a scene value out of range, a malformed data file.
/// `file` names the offending file (may be empty for command-line usage), `jsonPath` the
/// dotted path of the offending scene value (`model.tau`, `bounds[0].mesh`), or empty.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string jsonPath, const std::string& message);

  const std::string& file() const { return file_; }
  const std::string& jsonPath() const { return jsonPath_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_, jsonPath_, message_;
};

}  // namespace fieldray
