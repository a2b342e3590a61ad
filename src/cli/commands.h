// The fieldray sub-commands (docs/design.md §4). Each returns the exit status; errors are thrown
// (InputError → 2) and mapped once, in main().
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fieldray/scene/scene_desc.h"
#include "fieldray/session/session.h"
#include "render_options.h"

namespace fieldray::cli {

/// `fieldray render`: the options it shares with fieldray-mpi (render_options.h) and its own.
struct RenderOptions : CommonRenderOptions {
  std::string frames;     ///< animation sub-range "A:B" or "A" (inclusive); empty: all
  std::string saveScene;  ///< write the scene as rendered here
  bool saveSceneGiven = false;
};

struct ColorOptions {
  std::string input;
  std::vector<std::string> outputs;
  std::vector<std::string> overrides;
  bool quiet = false;
};

struct SweepOptions {
  std::string scene;
  std::vector<std::string> outputs;
  std::vector<std::string> overrides;
  std::vector<std::string> grid;  ///< KEY=V1,V2,... each
  Shorthands shorthands;          ///< as render's, for every tile
  bool quiet = false;
};

struct ConvertOptions {
  std::string input, output;
  std::string grid = "density";
  bool half = false;
  double tolerance = 0;
  double voxelSize = 0;             ///< resampling voxel size (world units); meshes need one
  std::optional<ValueRange> range;  ///< recorded range, and the one --normalize uses
  bool normalize = false;
  bool fog = false;  ///< level sets: convert to a fog volume
  /// --spacing: the grid's spacing along i, j, k, replacing the input's (its origin and axes
  /// directions kept); a SEG-Y cube's default is its headers' bins and sample interval.
  std::optional<Vec3d> spacing;
};

struct ViewOptions {
  std::string file;  ///< scene .json, field file, or property image .exr
  std::string bind = "127.0.0.1";
  int port = 8765;
  bool open = false;
  bool quiet = false;
};

int runRender(const RenderOptions& options);
int runConvert(const ConvertOptions& options);
int runSweep(const SweepOptions& options);
int runColor(const ColorOptions& options);
int runInfo(const std::string& file);
int runView(const ViewOptions& options);

}  // namespace fieldray::cli
