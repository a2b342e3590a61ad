// `fieldray sweep`: every combination of --set-grid values rendered and laid out as one
// labelled contact sheet (the paper's Figure 5), labelled through the image module.
// Columns: the values of the last --set-grid key; rows: the combinations of the others.

#include <cstdio>

#include "commands.h"
#include "fieldray/color/colorize.h"
#include "fieldray/io/image/image_codec.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"
#include "override_errors.h"
#include "render_image.h"

namespace fieldray::cli {
namespace {

struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

GridAxis parseGridAxis(const std::string& spec) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
    throw InputError("", "", "--set-grid expects KEY=V1,V2,..., got \"" + spec + "\"");
  GridAxis axis{spec.substr(0, eq), {}};
  const std::string rest = spec.substr(eq + 1);
  // Values are separated by the commas outside brackets, braces and strings, so arrays and
  // objects sweep too: --set-grid 'field.range=[0,1],[0,2]'.
  JsonScanner scanner;
  std::string value;
  auto finish = [&] {
    if (value.empty())
      throw InputError("", "", "--set-grid " + axis.key + ": empty value in \"" + rest + "\"");
    axis.values.push_back(value);
    value.clear();
  };
  for (char ch : rest) {
    if (scanner.next(ch) && ch == ',' && scanner.depth() == 0) {
      finish();
      continue;
    }
    value += ch;
  }
  if (!scanner.balanced())
    throw InputError(
        "", "", "--set-grid " + axis.key + ": unbalanced brackets or quotes in \"" + rest + "\"");
  finish();
  return axis;
}

std::string shortKey(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

}  // namespace

namespace {

int sweepScenes(const SweepOptions& options) {
  if (options.grid.empty())
    throw InputError("", "", "sweep needs at least one --set-grid KEY=V1,V2,...");
  std::vector<GridAxis> axes;
  for (const std::string& g : options.grid) axes.push_back(parseGridAxis(g));
  std::size_t count = 1;
  for (const GridAxis& a : axes) count *= a.values.size();
  if (count > 400)
    throw InputError("", "",
                     "sweep of " + std::to_string(count) + " images exceeds the limit of 400");
  for (const std::string& out : options.outputs) checkOutputPath(out);

  const std::unique_ptr<Session> session = Session::open(options.scene);
  const nlohmann::json base =
      session->withOverrides({}, options.overrides, options.shorthands);
  const std::size_t columns = axes.back().values.size(), rows = count / columns;
  const int pad = 4;
  std::vector<float> sheet;  // RGB, sheetW × sheetH, black between the tiles
  int tileW = 0, tileH = 0, sheetW = 0, sheetH = 0;
  const std::string font = labelFont();
  RenderOptions quiet;
  quiet.quiet = true;
  // The tiles share one load (the session's) unless a grid key is data-bearing.
  for (std::size_t index = 0; index < count; ++index) {
    // Mixed-radix digits of `index`, last axis fastest.
    nlohmann::json scene = base;
    std::string label;
    std::size_t rest = index;
    std::vector<std::size_t> digit(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {
      digit[a] = rest % axes[a].values.size();
      rest /= axes[a].values.size();
    }
    for (std::size_t a = 0; a < axes.size(); ++a) {
      applyOverride(scene, axes[a].key + "=" + axes[a].values[digit[a]]);
      label += (label.empty() ? "" : "  ") + shortKey(axes[a].key) + "=" + axes[a].values[digit[a]];
    }
    scene.erase("animation");
    const RenderedImage tile = renderReporting(*session, session->parse(scene), quiet).image;
    const int tileRows = int(tile.rgb.size() / (3 * std::size_t(tile.width)));  // legend too
    if (index == 0) {
      tileW = tile.width;
      tileH = tileRows;
      sheetW = int(columns) * (tileW + pad) + pad;
      sheetH = int(rows) * (tileH + pad) + pad;
      sheet.assign(3 * std::size_t(sheetW) * sheetH, 0.0f);
    }
    if (tile.width != tileW || tileRows != tileH)
      throw InputError(options.scene, "", "sweep tiles must all have the size of the first");
    const int x = pad + int(index % columns) * (tileW + pad),
              y = pad + int(index / columns) * (tileH + pad);
    // A row-by-row copy: the paste is too small to be worth an image library call.
    for (int row = 0; row < tileH; ++row)
      std::copy_n(&tile.rgb[3 * std::size_t(row) * tileW], 3 * std::size_t(tileW),
                  &sheet[3 * (std::size_t(y + row) * sheetW + x)]);
    CodecText text;  // no font found: no label
    text.size = std::max(10, tileH / 14);
    text.x = x + 6;
    text.y = y + text.size + 2;
    text.text = label;
    text.font = font;
    imageCodec().drawText(sheet.data(), sheetW, sheetH, text);
  }
  const std::vector<float>& rgb = sheet;
  ImageMetadata metadata = {{"fieldray:scene", base.dump()}, {"Software", "fieldray sweep"}};
  std::string grid;
  for (const std::string& g : options.grid) grid += (grid.empty() ? "" : " ") + g;
  metadata.emplace_back("fieldray:sweep", grid);
  writeImages(options.outputs, sheetW, sheetH, rgb, {}, metadata);
  if (!options.quiet)
    for (const std::string& out : options.outputs)
      std::fprintf(stderr, "fieldray: wrote %s\n", out.c_str());
  return 0;
}

}  // namespace

int runSweep(const SweepOptions& options) {
  return noteOverrides(options.overrides, [&] { return sweepScenes(options); });
}

}  // namespace fieldray::cli
