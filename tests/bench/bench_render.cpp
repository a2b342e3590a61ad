// fieldray_bench: render throughput beside its limit, in one process (README "Performance").
//   (a) smoke.vdb, 512², step 1 voxel: fieldray's render (Embree extent + HDDA + integrator)
//   (b) the limit: a bare dense trilinear loop over the same rays and steps (slab clip, no
//       Embree, no HDDA, no output), with the same integrator math
//   (c) the paper's workload: a 64×64×400 layered noise field at 512², all properties
//   (d) 1 vs all threads; time against pixel count
//   (f) the bracket mesh: load time, and tet crossings per second at 512²
// The whole-process comparison with vdb_render is tests/bench/run.sh.
// Usage: fieldray_bench [SMOKE.vdb]   (default ../shared/data/vdb/smoke.vdb beside the checkout)
#include <tbb/blocked_range2d.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "../support/mesh_util.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/camera.h"
#include "fieldray/trace/render.h"

using namespace fieldray;
using Clock = std::chrono::steady_clock;

namespace {

template <class F>
double bestSeconds(int repeats, F&& f) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

/// The bare loop: same camera rays, same lattice, same trilinear sampler and integrator.
unsigned long long bareDenseLoop(const Scene& scene, const GridField& grid,
                                 std::vector<float>& sink) {
  const int w = scene.view.image.width, h = scene.view.image.height;
  const Camera camera(scene.view.camera, w, h);
  sink.assign(std::size_t(w) * h, 0);
  std::atomic<unsigned long long> samples{0};
  tbb::parallel_for(
      tbb::blocked_range2d<int>(0, h, 16, 0, w, 16), [&](const tbb::blocked_range2d<int>& tile) {
        PropertyIntegrator integrator(scene.view.model.tau, scene.view.model.gamma, false);
        for (int y = tile.rows().begin(); y < tile.rows().end(); ++y)
          for (int x = tile.cols().begin(); x < tile.cols().end(); ++x) {
            const WorldRay ray = camera.pixelRay(x, y);
            const Vec3d o = grid.indexFromWorld.apply(ray.eye()),
                        d = grid.indexFromWorld.applyLinear(ray.dir());
            double t0 = 0, t1 = 1e300;
            for (int a = 0; a < 3; ++a) {
              const double ta = (0 - o[a]) / d[a], tb = (grid.extentMax[a] - o[a]) / d[a];
              t0 = std::max(t0, std::min(ta, tb));
              t1 = std::min(t1, std::max(ta, tb));
            }
            integrator.reset();
            if (t1 > t0) {
              auto rho = [&](double t) {
                return scene.view.normalization.density(grid.samples.sample(o + d * t));
              };
              integrator.begin(t0, rho(t0));
              for (double k = 1;; k += 1) {
                const double t = t0 + k * scene.view.step;
                if (t >= t1) break;
                integrator.extend(t, rho(t));
              }
              integrator.extend(t1, rho(t1));
            }
            sink[std::size_t(y) * w + x] = float(integrator.finish().A);
          }
        samples += integrator.samples();
      });
  return samples;
}

void report(const char* name, double seconds, const RenderStats& stats) {
  std::printf("%-44s %8.3f s  %7.2f Mrays/s  %8.1f Msamples/s\n", name, seconds,
              stats.rays / seconds / 1e6, stats.samples / seconds / 1e6);
}

std::unique_ptr<Scene> sceneFrom(const nlohmann::json& js, const std::string& file) {
  return buildScene(parseScene(js, file));
}

}  // namespace

/// Writes an n³ float32 volume: a smooth blob filling about a third of the box, zero outside
/// (the input of the convert benchmark in run.sh).
int writeVolume(const std::string& path, int n) {
  std::ofstream out(path, std::ios::binary);
  std::vector<float> row(n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const double x = 2.0 * i / n - 1, y = 2.0 * j / n - 1, z = 2.0 * k / n - 1;
        const double r2 = x * x + y * y + z * z;
        row[i] = r2 < 0.7 ? float((0.7 - r2) * (1.2 + std::sin(9 * x) * std::cos(7 * y))) : 0.0f;
      }
      out.write(reinterpret_cast<const char*>(row.data()),
                std::streamsize(row.size() * sizeof(float)));
    }
  return out ? 0 : 1;
}

namespace fs = std::filesystem;

/// (f) Load (read, tetrahedralise, adjacency, Embree) and render of the bracket mesh.
void benchBracket(int repeats) {
  const fs::path vtu =
      fs::path(FIELDRAY_SOURCE_DIR) / "../shared/data/fem/kiefer_bracket_quadtet.vtu";
  if (!fs::exists(vtu)) {
    std::printf("(f) skipped: %s not found\n", vtu.string().c_str());
    return;
  }
  nlohmann::json js = nlohmann::json::parse(R"({
    "field": {"type": "mesh", "range": [0, 12]},
    "camera": {"projection": "perspective", "eye": [1.3, -1.6, 1.4], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 34},
    "image": {"width": 512, "height": 512}, "model": {"tau": 6, "gamma": 1}})");
  js["field"]["file"] = vtu.string();
  std::unique_ptr<Scene> scene;
  const double load = bestSeconds(repeats, [&] { scene = sceneFrom(js, "bench.json"); });
  RenderStats stats;
  const double t = bestSeconds(repeats, [&] { renderProperties(*scene, {}, &stats); });
  // The crossings of that render, counted by the same walk without integrating.
  const auto& mesh = std::get<TetMeshField>(scene->data->field);
  const Camera camera(scene->view.camera, 512, 512);
  BoundaryScratch scratch;
  std::vector<RayInterval> intervals;
  unsigned long long crossings = 0;
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 512; ++x) {
      const WorldRay ray = camera.pixelRay(x, y);
      scene->data->boundary->intervals(ray, scene->view.clips, scratch, intervals);
      for (const RayInterval& iv : intervals)
        crossings += mesh.walk(ray.eye(), ray.dir(), iv.t0, iv.t1, iv.entryPrim,
                               [](std::int32_t, double, double) {});
    }
  std::printf("(f) bracket mesh, %zu tets: load %.3f s (target < 1)\n", mesh.tets.size(), load);
  report("    render 512^2", t, stats);
  std::printf("    %.1f M tet crossings in %.3f s = %.1f M crossings/s (target >= 20)\n\n",
              crossings / 1e6, t, crossings / t / 1e6);
}

namespace fieldray::bench {
int writeBlobs(const std::string& path);
int compareAlpha(const std::string& a, const std::string& b);
}  // namespace fieldray::bench

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--write-volume")
    return writeVolume(argv[2], std::atoi(argv[3]));
  if (argc == 3 && std::string(argv[1]) == "--write-blobs") return bench::writeBlobs(argv[2]);
  if (argc == 4 && std::string(argv[1]) == "--compare-alpha")
    return bench::compareAlpha(argv[2], argv[3]);
  const std::string smoke =
      argc > 1 ? argv[1]
               : (fs::path(FIELDRAY_SOURCE_DIR) / "../shared/data/vdb/smoke.vdb").string();
  const int repeats = 5;
  std::printf("fieldray_bench: best of %d, %u hardware threads\n\n", repeats,
              std::thread::hardware_concurrency());

  if (fs::exists(smoke)) {
    nlohmann::json js = nlohmann::json::parse(R"({
      "field": {"type": "vdb", "file": "", "grid": "density", "range": [0, 5.7]},
      "camera": {"projection": "perspective", "eye": [0, 0, 2.2], "target": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
      "image": {"width": 512, "height": 512},
      "model": {"tau": 2, "gamma": 5, "step": 1}})");
    js["field"]["file"] = fs::absolute(smoke).string();
    const auto scene = sceneFrom(js, "bench.json");  // sparse leaves, the default
    RenderStats stats;
    const double render = bestSeconds(repeats, [&] { renderProperties(*scene, {}, &stats); });
    report("(a) smoke 512^2 step 1: fieldray render", render, stats);
    nlohmann::json denseJs = js;
    denseJs["field"]["storage"] = "dense";
    const auto denseScene = sceneFrom(denseJs, "bench.json");
    RenderStats denseStats;
    const double dense =
        bestSeconds(repeats, [&] { renderProperties(*denseScene, {}, &denseStats); });
    report("    the same, storage dense", dense, denseStats);
    std::printf("    sparse / dense = %.2f (target <= 1), held %.1f MiB\n", render / dense,
                std::get<SparseGridField>(scene->data->field).samples.bytes() / 1048576.0);

    std::vector<float> sink;
    RenderStats bare{stats.rays, 0};
    const double limit = bestSeconds(repeats, [&] {
      bare.samples = bareDenseLoop(*denseScene, std::get<GridField>(denseScene->data->field), sink);
    });
    report("(b) same rays: bare dense trilinear loop", limit, bare);
    std::printf(
        "    fieldray / bare loop = %.2f (target <= 1.25); HDDA skipped %.0f%% of the samples\n\n",
        render / limit, 100.0 * (1 - double(stats.samples) / bare.samples));

    double oneThread = 0;
    for (int threads : {1, 2}) {
      tbb::global_control control(tbb::global_control::max_allowed_parallelism, threads);
      const double t = bestSeconds(3, [&] { renderProperties(*scene, {}, &stats); });
      std::printf("(d) smoke 512^2, %d thread(s): %.3f s\n", threads, t);
      if (threads == 1)
        oneThread = t;
      else
        std::printf("    speed-up 2 threads / 1 = %.2f (target >= 1.8)\n", oneThread / t);
    }
    // (e) the same view bounded by an 81,920-triangle sphere (smoke.vdb world units)
    const fs::path sphere = fs::temp_directory_path() / "fieldray-bench-sphere.obj";
    test::writeObj(sphere.string(), test::icosphere(Vec3d(-7.381, 40.476, 0.476), 40, 6));
    nlohmann::json bounded = js;
    bounded["bounds"] = {{{"mesh", sphere.string()}}};
    const auto boundedScene = sceneFrom(bounded, "bench.json");
    RenderStats boundedStats;
    const double withMesh =
        bestSeconds(repeats, [&] { renderProperties(*boundedScene, {}, &boundedStats); });
    report("(e) same, bounded by an 81,920-triangle mesh", withMesh, boundedStats);
    std::printf("    bounded / unbounded = %.2f (target <= 1.3)\n\n", withMesh / render);
    fs::remove(sphere);

    // (f) attributes (docs/design.md §1b): the same view with one and two attributes, grids
    // of the same file sampled at every sample (the density grid itself, read as raw values).
    for (int count : {1, 2}) {
      nlohmann::json attributed = js;
      for (int k = 0; k < count; ++k)
        attributed["field"]["attributes"]["a" + std::to_string(k)] = {{"grid", "density"}};
      const auto attributedScene = sceneFrom(attributed, "bench.json");
      RenderStats attributedStats;
      const double t =
          bestSeconds(repeats, [&] { renderProperties(*attributedScene, {}, &attributedStats); });
      report(count == 1 ? "(f) same, one attribute" : "    same, two attributes", t,
             attributedStats);
      std::printf("    with %d / without = %.2f\n", count, t / render);
    }
    std::printf("\n");

    for (int size : {256, 512, 1024}) {
      nlohmann::json sized = js;
      sized["image"] = {{"width", size}, {"height", size}};
      const auto s = sceneFrom(sized, "bench.json");
      const double t = bestSeconds(3, [&] { renderProperties(*s, {}, &stats); });
      std::printf("(d) smoke %4d^2: %.3f s, %.1f ns/pixel\n", size, t,
                  t / (double(size) * size) * 1e9);
    }
    std::printf("\n");
  } else {
    std::printf("(a, b, d) skipped: %s not found\n\n", smoke.c_str());
  }

  // (c) The paper's workload: 64×64×400 float samples of a layered, seismic-like field.
  const fs::path raw = fs::temp_directory_path() / "fieldray-bench-layers.raw";
  {
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0, 0.15f);
    std::ofstream out(raw, std::ios::binary);
    for (int k = 0; k < 400; ++k)
      for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) {
          const double depth =
              k + 6 * std::sin(i * 0.09) + 4 * std::cos(j * 0.07);  // folded layers
          const float v = float(std::sin(depth * 0.25) * std::exp(-0.002 * k) + noise(rng));
          out.write(reinterpret_cast<const char*>(&v), sizeof v);
        }
  }
  nlohmann::json layers = nlohmann::json::parse(R"({
    "field": {"type": "raw", "dims": [64, 64, 400], "dtype": "float32"},
    "camera": {"projection": "perspective", "eye": [1.2, 0.8, 1.6], "target": [0, 0, 0], "up": [0, 0, 1], "fov": 35},
    "image": {"width": 512, "height": 512},
    "model": {"tau": 2, "gamma": 2, "step": 1}})");
  layers["field"]["file"] = raw.string();
  const auto scene = sceneFrom(layers, "bench.json");
  RenderStats stats;
  const double t = bestSeconds(repeats, [&] { renderProperties(*scene, {}, &stats); });
  report("(c) 64x64x400 layers 512^2: all properties", t, stats);
  std::printf("    the paper (1988, on a VAX 11/780-class machine): 2550 s; ratio %.0fx\n",
              2550 / t);
  fs::remove(raw);
  benchBracket(repeats);
  return 0;
}
