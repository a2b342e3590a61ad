// The command-line shorthands for view keys (`--size`, `--view`, `--zoom`; docs/design.md §4)
// as one table, so that `fieldray render`, `fieldray sweep` and `fieldray-mpi render` take the
// same ones with the same checks (fieldray-mpi refused `--size` and `--view`). The values go
// into Session::withOverrides, which applies and checks them for every front end.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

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

}  // namespace fieldray::cli
