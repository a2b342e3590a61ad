// The first picture is one a user keeps (docs/design.md §3 and §2): quick looks with no options
// at 320 × 240, measured (tests/support/picture_metrics.h) on data the test writes and on the
// real data sets beside the checkout, and a layered seismic cube shown with time down.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/session/session.h"
#include "fieldray/trace/camera.h"
#include "picture_metrics.h"
#include "segy_util.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::PictureMetrics;
using test::TempDir;

PictureMetrics quickLook(const std::string& file, RenderedImage* out = nullptr) {
  auto session = Session::open(file);
  const SceneDesc desc = session->parse(session->withOverrides({}, {}, {"320x240", "", ""}));
  Rendering r = session->render(desc);
  const PictureMetrics m = test::measurePicture(r.image.rgb, r.image.channel("A"), 320, 240);
  if (out) *out = std::move(r.image);
  return m;
}

/// The bar: the data covers 10 % of the frame and spans 75 % of it (the silhouette fit: the box
/// alone framed smoke at 7.5 % and 70 %), bright enough, contrasted (the sequential map for
/// fields of one sign: cool-warm's dark warm end held smoke, the iron protein and the blobs at
/// 0.05–0.14), little blown out, no false-colour patches.
void expectKept(const PictureMetrics& m, const std::string& what) {
  EXPECT_GE(m.coverage, 0.10) << what;
  EXPECT_GE(m.span, 0.75) << what;
  EXPECT_GE(m.medianLuminance, 0.15) << what;
  EXPECT_GE(m.contrast, 0.25) << what;
  EXPECT_LE(m.blownOut, 0.10) << what;
  EXPECT_LE(m.patches, 0.02) << what;
  std::printf("%-28s coverage %.3f span %.3f median %.3f contrast %.3f blown %.3f patches %.4f\n",
              what.c_str(), m.coverage, m.span, m.medianLuminance, m.contrast, m.blownOut,
              m.patches);
}

/// Three Gaussian blobs of different strength at different depths, as a raw float32 grid with
/// an .nhdr header (a field a user might bring: peaks that overlap).
void writeBlobs(const TempDir& dir) {
  const int n = 48;
  std::vector<float> v(std::size_t(n) * n * n);
  const double centre[3][4] = {{0.3, 0.4, 0.3, 1.0}, {0.65, 0.55, 0.7, 0.5}, {0.5, 0.3, 0.5, 0.25}};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        double s = 0;
        for (const auto& c : centre) {
          const double dx = i / (n - 1.0) - c[0], dy = j / (n - 1.0) - c[1],
                       dz = k / (n - 1.0) - c[2];
          s += c[3] * std::exp(-(dx * dx + dy * dy + dz * dz) / (2 * 0.08 * 0.08));
        }
        v[(std::size_t(k) * n + j) * n + i] = float(s);
      }
  std::ofstream(dir.file("blobs.raw"), std::ios::binary)
      .write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * 4));
  test::writeText(dir.file("blobs.nhdr"),
                  "NRRD0004\ntype: float\ndimension: 3\nsizes: 48 48 48\nencoding: raw\n"
                  "endian: little\ndata file: blobs.raw\n");
}

TEST(FirstPicture, AFieldOfOurOwnIsOneAUserKeeps) {
  TempDir dir;
  writeBlobs(dir);
  const PictureMetrics m = quickLook(dir.file("blobs.nhdr"));
  expectKept(m, "blobs.nhdr");
}

TEST(FirstPicture, ALayeredSeismicCubeShowsItsLayersHorizontally) {
  TempDir dir;
  // 40 crosslines × 30 inlines × 16 samples: wider than deep; the value depends on time only.
  test::writeSegy(dir.file("layers.sgy"), 30, 40, 16,
                  [](int, int, int k) { return float(std::sin(0.9 * k)); });
  RenderedImage image;
  quickLook(dir.file("layers.sgy"), &image);
  // Rows are layers: along a row of covered pixels the colour barely changes, down a column it
  // does (time down, not looking down the time axis, where layers would be rings or columns).
  const std::vector<float>& A = image.channel("A");
  double alongRows = 0, downColumns = 0;
  int pairs = 0;
  for (int y = 60; y < 180; ++y)
    for (int x = 80; x < 240; ++x) {
      const std::size_t i = std::size_t(y) * 320 + x;
      if (!(A[i] > 0 && A[i + 1] > 0 && A[i + 320] > 0)) continue;
      for (int c = 0; c < 3; ++c) {
        alongRows += std::abs(image.rgb[3 * i + c] - image.rgb[3 * (i + 1) + c]);
        downColumns += std::abs(image.rgb[3 * i + c] - image.rgb[3 * (i + 320) + c]);
      }
      ++pairs;
    }
  ASSERT_GT(pairs, 1000);
  EXPECT_GT(downColumns, 4 * alongRows) << alongRows / pairs << " " << downColumns / pairs;
}

TEST(FirstPicture, AFramingCameraFramesWhereTheEmitterIsVisible) {
  // A Gaussian of σ = 2 voxels at index (8, 8, 8) of a 33³ grid (fit: index i at (i − 16)/32).
  TempDir dir;
  const double sigma = 2, c = 8;
  test::writeRawFloat(dir.file("g.raw"), 33, 33, 33, [&](int i, int j, int k) {
    const double r2 = (i - c) * (i - c) + (j - c) * (j - c) + (k - c) * (k - c);
    return std::exp(-r2 / (2 * sigma * sigma));
  });
  const nlohmann::json scene = {{"field",
                                 {{"type", "raw"},
                                  {"file", dir.file("g.raw")},
                                  {"dims", {33, 33, 33}},
                                  {"dtype", "float32"}}},
                                {"model", {{"tau", 1}, {"gamma", 1}}}};
  const auto built = buildScene(parseScene(scene, dir.file("s.json")));
  Vec3d lo = built->data->extentMin, hi = built->data->extentMax;
  visibleBox(built->view, lo, hi,
             [&](const View& look) { return renderOpacity(*built->data, look); });
  // Along a line at distance r from the centre ∫ρ = L0 e^(−r²/2σ²), L0 = σ√(2π)/32 (fitted
  // units), and A = 1 − e^(−τ∫ρ): a look's pixel counts where A(r) ≥ 5 % of A(0).
  const double L0 = sigma * std::sqrt(2 * M_PI) / 32;
  const double r = sigma * std::sqrt(-2 * std::log(-std::log1p(-0.05 * -std::expm1(-L0)) / L0));
  for (int a = 0; a < 3; ++a) {
    // Within a look's pixel (half a voxel) and the pixel it is grown by, of ±r about the centre.
    EXPECT_NEAR(lo[a], (c - r - 16) / 32, 1.1 / 32) << a;
    EXPECT_NEAR(hi[a], (c + r - 16) / 32, 1.1 / 32) << a;
  }
  // The framing camera looks at that box, not at the extent's centre.
  EXPECT_NEAR(built->view.camera.target.x(), 0.5 * (lo.x() + hi.x()), 1e-12);
}

// A thin Gaussian rod along the box's diagonal, off the box's centre: the box of where it is
// visible frames it with room to spare (a diagonal's box is mostly empty); the silhouette fit
// centres it and fills the frame with it, and leaves it whole.
TEST(FirstPicture, TheSilhouetteIsCentredAndFillsTheFrame) {
  TempDir dir;
  test::writeRawFloat(dir.file("rod.raw"), 40, 40, 40, [](int i, int j, int k) {
    // Distance from the line through (4, 4, 8) along (1, 1, 0.5), and a length along it.
    const double p[3] = {i - 4.0, j - 4.0, k - 8.0}, d[3] = {2 / 3.0, 2 / 3.0, 1 / 3.0};
    const double t = p[0] * d[0] + p[1] * d[1] + p[2] * d[2];
    double r2 = 0;
    for (int a = 0; a < 3; ++a) r2 += (p[a] - t * d[a]) * (p[a] - t * d[a]);
    return t < 0 || t > 30 ? 0.0 : std::exp(-r2 / 4);
  });
  const nlohmann::json scene = {{"field",
                                 {{"type", "raw"},
                                  {"file", dir.file("rod.raw")},
                                  {"dims", {40, 40, 40}},
                                  {"dtype", "float32"}}},
                                {"image", {{"width", 160}, {"height", 120}}}};
  for (const char* frame : {"auto", "box"}) {
    nlohmann::json s = scene;
    const auto built = buildScene(parseScene(s, dir.file("s.json")));
    View view = built->view;
    if (std::string(frame) == "box")  // the box framing alone, as before the fit
      view.camera = framingCamera(view.framedLo, view.framedHi, CameraDesc{}, 160, 120);
    const std::vector<float> A = renderOpacity(*built->data, view);
    const float most = *std::max_element(A.begin(), A.end());
    int x0 = 160, x1 = -1, y0 = 120, y1 = -1;
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 160; ++x)
        if (A[std::size_t(y) * 160 + x] >= 0.05f * most)
          x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    const double fill = std::max((x1 - x0 + 1) / 160.0, (y1 - y0 + 1) / 120.0);
    const double cx = (x0 + x1 + 1) / 160.0 - 1, cy = (y0 + y1 + 1) / 120.0 - 1;
    std::printf("%s: fill %.3f centre %.3f %.3f\n", frame, fill, cx, cy);
    if (std::string(frame) == "box") {
      EXPECT_LT(fill, 0.85);  // the case the fit is for
      continue;
    }
    EXPECT_GE(fill, 0.88);
    EXPECT_LT(std::abs(cx), 0.05);
    EXPECT_LT(std::abs(cy), 0.05);
    EXPECT_TRUE(x0 > 0 && y0 > 0 && x1 < 159 && y1 < 119) << "the rod is whole";
  }
}

TEST(FirstPicture, ViewsTakeAnUpAZoomMagnifiesAndWideImagesAreFramedFromAfar) {
  TempDir dir;
  writeBlobs(dir);
  auto session = Session::open(dir.file("blobs.nhdr"));
  auto viewOf = [&](const nlohmann::json& patch) {
    const SceneDesc desc = session->parse(session->withOverrides(patch));
    return makeView(*session->data(desc), desc);
  };
  const View up = viewOf({{"camera", {{"view", "iso"}, {"up", {0, 0, -1}}}}});
  EXPECT_EQ(up.camera.up, Vec3d(0, 0, -1));
  // Zoom 2 keeps the eye and halves the field of view's tangent: the covered area grows ~4×.
  auto covered = [&](const nlohmann::json& patch) {
    const SceneDesc desc = session->parse(session->withOverrides(patch, {}, {"160x120", "", ""}));
    const Rendering rendering = session->render(desc);
    const std::vector<float>& A = rendering.image.channel("A");
    return std::count_if(A.begin(), A.end(), [](float a) { return a >= 0.01; });
  };
  // (Framing the extent, where the blobs leave room to grow into.)
  const auto once = covered({{"camera", {{"view", "auto"}, {"frame", "extent"}}}});
  const auto twice = covered({{"camera", {{"view", "auto"}, {"frame", "extent"}, {"zoom", 2}}}});
  EXPECT_GT(double(twice), 3.0 * once);
  EXPECT_EQ(viewOf({{"camera", {{"view", "auto"}, {"zoom", 2}}}}).camera.eye,
            viewOf({{"camera", {{"view", "auto"}}}}).camera.eye);
  // A 4:1 image: the 40° field of view spans its width, not its height.
  const View wide = viewOf({{"image", {{"width", 400}, {"height", 100}}}});
  EXPECT_NEAR(std::tan(0.5 * wide.camera.fovDegrees * M_PI / 180), std::tan(20 * M_PI / 180) / 4,
              1e-12);
}

TEST(FirstPicture, TheRealDataSetsAreOnesAUserKeeps) {
  int measured = 0;
  for (const char* file : {"vdb/smoke.vdb", "seismic/f3.sgy", "fem/post.vtk", "dense/ironProt.vtk",
                           "dense/headsq/quarter.nhdr"}) {
    const std::string path = test::sharedData(file);
    if (path.empty()) continue;
    expectKept(quickLook(path), file);
    ++measured;
  }
  if (!measured) GTEST_SKIP() << "no ../shared/data";
}

}  // namespace
}  // namespace fieldray
