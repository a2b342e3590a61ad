// fieldray: command-line entry point. The one place that catches: InputError → exit 2,
// any other failure → exit 1, each as one line "fieldray: error: …" on stderr.
#include <tbb/global_control.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "fieldray/util/error.h"
#include "fieldray/util/temp_files.h"
#include "render_options.h"

namespace {

/// Levenshtein distance of two short words (command names), by the textbook recurrence; too
/// small a job for a library.
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fieldray;
  // Past a file-size limit a write should fail (EFBIG) and be reported, not kill the process
  // with a half-written temporary file left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  removeTemporaryFilesOnSignal();  // no ".NAME.tmpPID" left by Ctrl-C during a write
  CLI::App app{"fieldray: a ray tracer for 3D scalar fields (Sabella 1988)", "fieldray"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all");
  app.set_version_flag("--version", "fieldray " FIELDRAY_VERSION);
  int threads = 0;

  cli::RenderOptions render;
  auto* renderCmd = app.add_subcommand(
      "render", "render a scene file, or take a quick look at a field file (.vdb, .nrrd, …)");
  cli::addRenderOptions(*renderCmd, render);  // as fieldray-mpi render takes them
  renderCmd->add_option("--frames", render.frames,
                        "animation frames to render: A:B (inclusive) or A");
  CLI::Option* saveScene = renderCmd->add_option(
      "--save-scene", render.saveScene,
      "also write the scene as rendered (overrides applied) to this JSON file");

  cli::ColorOptions color;
  auto* colorCmd = app.add_subcommand("color", "re-map a saved property image (.exr) into colour");
  colorCmd->add_option("input", color.input, "property image written by render")->required();
  colorCmd->add_option("-o,--output", color.outputs, "output image; repeatable")
      ->required()
      ->allow_extra_args(false);
  colorCmd
      ->add_option("--set", color.overrides,
                   "override a colour value: color.KEY=VALUE, or color=LOOK (paper, auto)")
      ->allow_extra_args(false);
  colorCmd->add_flag("-q,--quiet", color.quiet, "print nothing but errors and warnings");

  cli::SweepOptions sweep;
  auto* sweepCmd =
      app.add_subcommand("sweep", "render every combination of values as one labelled sheet");
  sweepCmd->add_option("scene", sweep.scene, "scene JSON file")->required();
  sweepCmd->add_option("--set-grid", sweep.grid, "KEY=V1,V2,...: one axis of the sweep; repeatable")
      ->required()
      ->allow_extra_args(false);
  sweepCmd
      ->add_option("--set", sweep.overrides, "override a scene value for every image: KEY=VALUE")
      ->allow_extra_args(false);
  sweepCmd
      ->add_option("-o,--output", sweep.outputs, "the contact sheet (.png, .exr, ...); repeatable")
      ->required()
      ->allow_extra_args(false);
  cli::addShorthandOptions(*sweepCmd, sweep.shorthands, "every tile");
  sweepCmd->add_flag("-q,--quiet", sweep.quiet, "do not say what was written");
  sweepCmd->add_option("--threads", threads, "worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));

  cli::ConvertOptions convert;
  auto* convertCmd =
      app.add_subcommand("convert",
                         "convert a volume (.vdb, .nrrd, .nhdr, .vtk, .vti, .sgy, .mhd, .mha, "
                         "scene .json) or a mesh (.vtu, .msh, .vtk) to a VDB float grid");
  convertCmd->add_option("input", convert.input, "input volume")->required();
  convertCmd->add_option("output", convert.output, "output .vdb")->required();
  convertCmd->add_option("--grid", convert.grid, "grid name (default density)");
  convertCmd->add_flag("--half", convert.half, "store values as 16-bit floats");
  convertCmd->add_option("--voxel-size", convert.voxelSize,
                         "resample at voxel size H (world units); required for meshes");
  std::vector<double> convertRange;
  convertCmd
      ->add_option("--range", convertRange,
                   "LO,HI: the value range recorded, and used by --normalize")
      ->expected(2)
      ->delimiter(',');
  std::vector<double> convertSpacing;
  convertCmd
      ->add_option("--spacing", convertSpacing,
                   "SX,SY,SZ: the grid's spacing along i, j, k (world units; the input's own "
                   "replaced, its origin kept)")
      ->expected(3)
      ->delimiter(',');
  convertCmd->add_flag("--normalize", convert.normalize,
                       "store (v - lo)/(hi - lo) clamped to [0, 1]");
  convertCmd->add_flag("--fog", convert.fog, "convert a level set to a fog volume");
  convertCmd
      ->add_option("--tolerance", convert.tolerance,
                   "values within T of the background 0 become inactive")
      ->check(CLI::NonNegativeNumber);

  std::string infoFile;
  auto* infoCmd = app.add_subcommand("info", "describe a data file");
  infoCmd->add_option("file", infoFile, "data file")->required();

  cli::ViewOptions view;
  auto* viewCmd = app.add_subcommand(
      "view", "explore a scene in the browser: camera, model and colour live (local web page)");
  viewCmd->add_option("file", view.file, "scene JSON file, field file, or property image .exr")
      ->required();
  viewCmd->add_option("--port", view.port, "TCP port (default 8765; 0: any free port)")
      ->check(CLI::Range(0, 65535));
  viewCmd->add_option("--bind", view.bind,
                      "address to listen on (default 127.0.0.1; another exposes the page)");
  viewCmd->add_flag("--open", view.open, "open the page in the desktop's browser");
  viewCmd->add_flag("-q,--quiet", view.quiet, "no request log on stderr");
  viewCmd->add_option("--threads", threads, "worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));

  try {
    if (argc > 1 && argv[1][0] != '-') {
      // An unknown command: say which one was meant (CLI11 would only say one is required).
      const std::string given = argv[1];
      std::string nearest;
      std::size_t best = std::string::npos;
      for (const CLI::App* sub : app.get_subcommands({})) {
        const std::size_t d = editDistance(given, sub->get_name());
        if (d == 0) best = 0;
        if (d < best) best = d, nearest = sub->get_name();
      }
      if (best != 0)
        throw InputError("", "",
                         "unknown command \"" + given + "\"" +
                             (best <= 2 ? " (did you mean \"" + nearest + "\"?)" : "") +
                             "; commands: render, view, color, sweep, convert, info");
    }
    app.parse(argc, argv);
    std::unique_ptr<tbb::global_control> parallelism;
    if (*renderCmd) threads = render.threads;
    if (threads > 0)
      parallelism = std::make_unique<tbb::global_control>(
          tbb::global_control::max_allowed_parallelism, threads);
    if (*renderCmd) {
      render.saveSceneGiven = saveScene->count() > 0;  // `--save-scene ""` is an error, not none
      return cli::runRender(render);
    }
    if (*colorCmd) return cli::runColor(color);
    if (*sweepCmd) return cli::runSweep(sweep);
    if (*convertCmd) {
      if (!convertRange.empty()) {
        if (!(convertRange[1] > convertRange[0])) throw InputError("", "", "--range needs LO < HI");
        convert.range = ValueRange{convertRange[0], convertRange[1]};
      }
      if (!convertSpacing.empty()) {
        for (double h : convertSpacing)
          if (!(h > 0) || !std::isfinite(h))
            throw InputError("", "", "--spacing needs three finite spacings > 0");
        convert.spacing = Vec3d(convertSpacing[0], convertSpacing[1], convertSpacing[2]);
      }
      return cli::runConvert(convert);
    }
    if (*infoCmd) return cli::runInfo(infoFile);
    if (*viewCmd) return cli::runView(view);
    return 0;
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "fieldray: error: " << e.what() << " (see fieldray --help)\n";
    return 2;
  } catch (const InputError& e) {
    std::cerr << "fieldray: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fieldray: error: internal: " << e.what() << "\n";
    return 1;
  }
}
