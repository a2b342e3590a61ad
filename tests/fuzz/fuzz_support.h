// What every fuzz target shares (README "Fuzzing"). fieldray's readers take file names, so an
// input is written to a file of the reader's extension in a folder of its own, then read the
// way `fieldray render` reads it. The contract under test is the command line's: bad input may
// only end in an InputError (exit 2, one line). Any other exception escapes to libFuzzer
// (an "uncaught exception" finding: the CLI would have exited 1 with "internal:"), and
// crashes, hangs, leaks and undefined behaviour are the sanitizers' findings.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "fieldray/scene/scene_data.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"

namespace fieldray::fuzz {

/// The per-process folder the inputs are written into (removed at exit).
class InputFolder {
 public:
  InputFolder()
      : path_(std::filesystem::temp_directory_path() /
              ("fieldray-fuzz-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
    // Claims that pass every check are still bounded: a reader may allocate at most this.
    // 256 MiB: an allocation that passes is filled in well under the 10 s timeout under ASan.
    ::setenv("FIELDRAY_MEMORY_LIMIT", "256M", 0);
  }
  ~InputFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  /// Writes the input as `input<extension>` and returns its path.
  std::string write(const std::uint8_t* data, std::size_t size, const std::string& extension) {
    const std::string file = (path_ / ("input" + extension)).string();
    std::ofstream(file, std::ios::binary | std::ios::trunc)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    return file;
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline InputFolder& inputFolder() {
  static InputFolder folder;  // one per fuzzing process; libFuzzer gives no other hook
  return folder;
}

/// Parses the scene, loads its data and renders a tiny image of every mode's defaults, as
/// `fieldray render` would; InputError (the expected answer to bad input) is swallowed.
inline void renderScene(const nlohmann::json& scene, const std::string& sceneFile) {
  try {
    const SceneDesc desc = parseScene(scene, sceneFile);
    const auto data = loadSceneData(desc);
    const View view = makeView(*data, desc);
    (void)renderImage(*data, view);
  } catch (const InputError& e) {
    if (std::getenv("FIELDRAY_FUZZ_VERBOSE")) std::fprintf(stderr, "%s\n", e.what());
  }
}

}  // namespace fieldray::fuzz
