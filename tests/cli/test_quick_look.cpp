// `fieldray render FILE`: a quick look at a field file without a scene, the framing camera,
// --size, --view and --save-scene (issue #16).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "fieldray/io/image/image_io.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::runFieldray;
using test::TempDir;

/// A legacy VTK STRUCTURED_POINTS file of nx × ny × nz samples of v(i, j, k), ASCII.
template <class Fn>
void writeVtkGrid(const std::string& path, int nx, int ny, int nz, Fn v) {
  std::ostringstream s;
  s << "# vtk DataFile Version 3.0\nthin\nASCII\nDATASET STRUCTURED_POINTS\n"
    << "DIMENSIONS " << nx << " " << ny << " " << nz << "\nORIGIN 0 0 0\nSPACING 1 1 1\n"
    << "POINT_DATA " << nx * ny * nz << "\nSCALARS v float 1\nLOOKUP_TABLE default\n";
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) s << v(i, j, k) << "\n";
  test::writeText(path, s.str());
}

double coveredShare(const std::string& exr) {
  ImageMetadata meta;
  const PropertyImage img = readPropertyImage(exr, meta);
  std::size_t covered = 0;
  for (float a : img.A) covered += a > 0;
  return double(covered) / img.pixelCount();
}

TEST(QuickLook, AFieldFileRendersFramedOnItsBroadestSide) {
  TempDir dir;
  // 9 × 5 × 41: long along z, thin along y. Seen end-on (the old default, down −z) it filled
  // a few per cent of the image; framed on its broadest side (x–z) it spans the height.
  writeVtkGrid(dir.file("thin.vtk"), 9, 5, 41,
               [](int i, int, int k) { return 1 + 0.01 * (i + k); });
  std::string err;
  ASSERT_EQ(runFieldray("render " + dir.file("thin.vtk") + " -o " + dir.file("q.exr") +
                            " --size 64x64 --save-scene " + dir.file("q.json"),
                        &err),
            0)
      << err;
  EXPECT_NE(err.find("fieldray: wrote " + dir.file("q.exr")), std::string::npos) << err;
  const double share = coveredShare(dir.file("q.exr"));
  EXPECT_GT(share, 0.15) << "9/41 of the width, 95% of the height";
  // The saved scene is the whole scene: rendering it gives the same image.
  ASSERT_EQ(runFieldray("render " + dir.file("q.json") + " -q -o " + dir.file("again.exr")), 0);
  ImageMetadata m1, m2;
  const PropertyImage a = readPropertyImage(dir.file("q.exr"), m1);
  const PropertyImage b = readPropertyImage(dir.file("again.exr"), m2);
  EXPECT_EQ(a.width, 64);
  EXPECT_EQ(a.A, b.A);
  EXPECT_EQ(a.M, b.M);
  // Every named view frames the field too.
  for (const char* view : {"front", "back", "left", "right", "top", "bottom", "iso"}) {
    ASSERT_EQ(runFieldray("render " + dir.file("thin.vtk") + " -q -o " + dir.file("v.exr") +
                          " --size 48x32 --view " + view),
              0)
        << view;
    EXPECT_GT(coveredShare(dir.file("v.exr")), 0.02) << view;
  }
  EXPECT_GT(coveredShare(dir.file("v.exr")), 0.1) << "iso";
}

TEST(QuickLook, BadShorthandsAreOneLineErrors) {
  TempDir dir;
  writeVtkGrid(dir.file("g.vtk"), 3, 3, 3, [](int i, int, int) { return double(i); });
  std::string err;
  EXPECT_EQ(
      runFieldray("render " + dir.file("g.vtk") + " -o " + dir.file("x.png") + " --size 64", &err),
      2);
  EXPECT_NE(err.find("--size: expected WxH"), std::string::npos) << err;
  EXPECT_EQ(
      runFieldray("render " + dir.file("g.vtk") + " -o " + dir.file("x.png") + " --view sideways",
                  &err),
      2);
  EXPECT_NE(err.find("camera.view"), std::string::npos) << err;
  EXPECT_EQ(runFieldray("render " + dir.file("") + " -o " + dir.file("x.png"), &err), 2);
  EXPECT_FALSE(test::fs::exists(dir.file("x.png")));
}

}  // namespace
}  // namespace fieldray
