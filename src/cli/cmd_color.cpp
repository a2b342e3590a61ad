// `fieldray color`: a saved property image re-mapped into colour and written (the colour
// phase itself is the library's session/recolor.h, shared with every render and with Python).
#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/session/recolor.h"
#include "fieldray/util/error.h"

namespace fieldray::cli {

int runColor(const ColorOptions& options) {
  for (const std::string& out : options.outputs) {
    checkOutputPath(out);
    std::error_code ec;  // the same file by any path (a link, ./, another spelling)
    if (out == options.input ||
        (std::filesystem::exists(out, ec) && std::filesystem::equivalent(out, options.input, ec)))
      throw InputError(out, "", "output would overwrite the input");
  }
  SavedProperties saved = readSavedProperties(options.input);
  for (const std::string& assignment : options.overrides) {
    // color.KEY=VALUE, or color=LOOK (a named look, "paper" or "auto") or a whole block
    if (assignment.rfind("color.", 0) != 0 && assignment.rfind("color=", 0) != 0)
      throw InputError("", "",
                       "--set: fieldray color only changes color.* keys (or color=LOOK), got \"" +
                           assignment + "\"");
    applyOverride(saved.scene, assignment);
  }
  const ColoredImage colored =
      recolor(saved.properties, saved.scene, options.input, std::move(saved.kept));
  writeImages(options.outputs, saved.properties.width, saved.properties.height, colored.rgb,
              propertyChannels(saved.properties), colored.metadata);
  if (!options.quiet)
    for (const std::string& out : options.outputs)
      std::fprintf(stderr, "fieldray: wrote %s\n", out.c_str());
  return 0;
}

}  // namespace fieldray::cli
