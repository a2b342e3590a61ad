// The options every render-like command takes, as one table: the shorthands for view keys
// (`--size`, `--view`, `--zoom`; docs/design.md §4) of `fieldray render`, `fieldray sweep` and
// `fieldray-mpi render`, and the rest of a render's command line (the scene, `-o`, `--set`,
// `--threads`, `-q`, `--stats`) of `fieldray render` and `fieldray-mpi render`, with the same
// names, checks and help text (fieldray-mpi once refused `--size` and `--view`). The values go
// into Session::withOverrides, which applies and checks them for every front end.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "fieldray/session/session.h"

namespace fieldray::cli {

/// Adds the shorthands to `command`, writing into `shorthands`; `what` says what they set
/// ("the image", "every tile's").
inline void addShorthandOptions(CLI::App& command, Shorthands& shorthands,
                                const std::string& what = "the image") {
  // A shorthand given empty (`--zoom ''`) is an error, not the shorthand left out.
  const CLI::Validator nonEmpty(
      [](std::string& value) {
        return value.empty() ? std::string("an empty value") : std::string();
      },
      "", "non-empty");
  command
      .add_option("--size", shorthands.size, what + " size WxH (sets image.width, image.height)")
      ->check(nonEmpty);
  command
      .add_option("--view", shorthands.view,
                  "frame " + what +
                      " from front, back, left, right, top, bottom, iso or auto, "
                      "or for scans anterior, posterior, superior, inferior (sets camera.view)")
      ->check(nonEmpty);
  command
      .add_option("--zoom", shorthands.zoom,
                  "magnify " + what + " about the view's target by Z (sets camera.zoom)")
      ->check(nonEmpty);
}

/// A render's command line, as `fieldray render` and `fieldray-mpi render` share it.
struct CommonRenderOptions {
  std::string scene;  ///< a scene file, or a data file (the quick look)
  std::vector<std::string> outputs, overrides;
  Shorthands shorthands;
  int threads = 0;  ///< 0: every core
  bool quiet = false, stats = false;
};

/// Adds the scene argument, -o, --set, the shorthands, --threads, -q and --stats; `threadsPer`
/// says where the thread cap applies ("" or " per rank").
inline void addRenderOptions(CLI::App& command, CommonRenderOptions& options,
                             const std::string& threadsPer = "") {
  command.add_option("scene", options.scene, "scene JSON file, or a field file (a quick look)")
      ->required();
  command
      .add_option("-o,--output", options.outputs,
                  "output image (.exr, .png, .tif, .jpg); repeatable")
      ->allow_extra_args(false);
  command
      .add_option("--set", options.overrides,
                  "override a scene value: KEY=VALUE (dotted KEY, JSON VALUE)")
      ->allow_extra_args(false);
  addShorthandOptions(command, options.shorthands);
  command
      .add_option("--threads", options.threads,
                  "worker threads" + threadsPer + " (default: all cores)")
      ->check(CLI::Range(1, 1024));
  command.add_flag("-q,--quiet", options.quiet, "print nothing but errors and warnings");
  command.add_flag("--stats", options.stats,
                   "print phase timings, throughput and peak memory on stderr");
}

}  // namespace fieldray::cli
