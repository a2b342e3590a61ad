// fieldray's PLY reader (io/mesh/mesh_ply.h): a mesh the test builds, written in
// all three encodings with properties and elements the reader must skip, read back exactly;
// then every truncation and single-byte change of a binary file, each of which must load or be
// refused with an InputError (the sanitizer build runs this too).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>

#include "fieldray/io/mesh/mesh_io.h"
#include "fieldray/io/mesh/mesh_ply.h"
#include "fieldray/util/error.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::TempDir;

/// A unit cube as 6 quads, so the reader's fan split is exercised: 8 vertices, 12 triangles.
const double kCorners[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                               {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int kQuads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                          {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};

bool hostIsBigEndian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

template <class T>
void put(std::string& out, T value, bool bigEndian) {
  char raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof raw);
  if (bigEndian != hostIsBigEndian()) std::reverse(raw, raw + sizeof raw);
  out.append(raw, sizeof raw);
}

/// The cube with, per vertex, a colour (uchar ×3, between x and y) and a list property; an
/// element "material" before the faces; per face, an int flag after the indices.
std::string cubePly(const std::string& format) {
  std::string out = "ply\r\nformat " + format +
                    " 1.0\ncomment written by test_ply\nelement vertex 8\nproperty float x\n"
                    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                    "property double y\nproperty float z\nproperty list uchar short tags\n"
                    "element material 2\nproperty float shine\n"
                    "element face 6\nproperty list uchar int vertex_indices\nproperty int flag\n"
                    "end_header\n";
  const bool ascii = format == "ascii", big = format == "binary_big_endian";
  for (const auto& c : kCorners) {
    if (ascii) {
      out += std::to_string(c[0]) + " 10 20 30 " + std::to_string(c[1]) + " " +
             std::to_string(c[2]) + " 2 -1 7\n";
      continue;
    }
    put(out, float(c[0]), big);
    out += "\x0a\x14\x1e";
    put(out, double(c[1]), big);
    put(out, float(c[2]), big);
    put(out, std::uint8_t(2), big);
    put(out, std::int16_t(-1), big);
    put(out, std::int16_t(7), big);
  }
  for (int m = 0; m < 2; ++m) ascii ? void(out += "0.5\n") : put(out, 0.5f, big);
  for (const auto& q : kQuads) {
    if (ascii) {
      out += "4 " + std::to_string(q[0]) + " " + std::to_string(q[1]) + " " + std::to_string(q[2]) +
             " " + std::to_string(q[3]) + " 1\n";
      continue;
    }
    put(out, std::uint8_t(4), big);
    for (int v : q) put(out, std::int32_t(v), big);
    put(out, std::int32_t(1), big);
  }
  return out;
}

void expectCube(const TriangleMesh& mesh) {
  ASSERT_EQ(mesh.vertices.size(), 8u);
  for (int v = 0; v < 8; ++v)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(mesh.vertices[v][a], kCorners[v][a]) << v << " " << a;
  ASSERT_EQ(mesh.triangles.size(), 12u);
  for (int f = 0; f < 6; ++f) {
    const std::array<std::uint32_t, 3> first{
        std::uint32_t(kQuads[f][0]), std::uint32_t(kQuads[f][1]), std::uint32_t(kQuads[f][2])};
    const std::array<std::uint32_t, 3> second{
        std::uint32_t(kQuads[f][0]), std::uint32_t(kQuads[f][2]), std::uint32_t(kQuads[f][3])};
    EXPECT_EQ(mesh.triangles[2 * f], first);
    EXPECT_EQ(mesh.triangles[2 * f + 1], second);
  }
}

TEST(Ply, EveryEncodingReadsTheCubeExactlySkippingOtherProperties) {
  TempDir dir;
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    const std::string path = dir.file("cube.ply");
    test::writeText(path, cubePly(format));
    EXPECT_TRUE(isPlyFile(path));
    expectCube(loadPlyMesh(path, "bounds[0].mesh"));
    // Through the common entry point too, and it is a closed solid of volume 1.
    TriangleMesh mesh = loadTriangleMesh(path, "bounds[0].mesh");
    EXPECT_DOUBLE_EQ(checkClosedMesh(mesh, path, "bounds[0].mesh").volume, 1.0);
  }
}

TEST(Ply, HostileCountsAndIndicesNameTheProblem) {
  TempDir dir;
  const std::string path = dir.file("bad.ply");
  auto expectRefused = [&](const std::string& bytes, const std::string& mentions) {
    test::writeText(path, bytes);
    try {
      loadPlyMesh(path, "bounds[0].mesh");
      ADD_FAILURE() << "accepted: " << mentions;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(mentions), std::string::npos) << what;
      EXPECT_NE(what.find("bounds[0].mesh"), std::string::npos) << what;
    }
  };
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n";
  test::writeText(path, header + vertices + "3 0 1 2\n");
  EXPECT_EQ(loadPlyMesh(path, "m").triangles.size(), 1u);
  expectRefused(header + vertices + "3 0 1 3\n", "refers to vertex 3 of 3");
  expectRefused(header + vertices + "3 0 -1 2\n", "refers to vertex -1");
  expectRefused(header + vertices + "3 0 1\n", "runs past the file's end");
  expectRefused(header + vertices + "3 0 1           \n", "ends before");
  expectRefused(header + vertices + "3 0 1.5 2\n", "not a number");
  expectRefused(header + vertices + "3 0 inf 2\n", "not a number");
  // Found by fuzzing: an index far beyond any integer type (its message once cast it to one).
  expectRefused(header + vertices + "3 0 6e25 2\n", "refers to vertex 6");
  expectRefused(header + vertices + "1e300 0 1 2\n", "a list of 1e+300 items");
  expectRefused(header + vertices + "200 0 1 2\n", "runs past the file's end");
  std::string huge = header;
  huge.replace(huge.find("vertex 3"), 8, "vertex 1000000000");
  expectRefused(huge + vertices, "claims 1000000000 items");
  expectRefused("ply\nformat ascii 1.0\nelement vertex 3\n", "no end_header");
  // Found by fuzzing: an element of no properties and 1.6e13 items holds no bytes; it is
  // skipped at once (this test would time out otherwise).
  std::string empty = header;
  empty.insert(empty.find("element face"), "element nothing 16666666666333\n");
  test::writeText(path, empty + vertices + "3 0 1 2\n");
  EXPECT_EQ(loadPlyMesh(path, "m").triangles.size(), 1u);
  expectRefused("ply\nformat ascii 2.0\nend_header\n", "format version");
  expectRefused("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n",
                "without x, y and z");
  expectRefused("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n",
                "unknown property type");
}

TEST(Ply, EveryTruncationAndByteChangeIsRefusedOrRead) {
  TempDir dir;
  const std::string path = dir.file("m.ply");
  for (const char* format : {"binary_little_endian", "ascii"}) {
    SCOPED_TRACE(format);
    const std::string good = cubePly(format);
    auto attempt = [&](const std::string& bytes) {
      test::writeText(path, bytes);
      try {
        TriangleMesh mesh = loadPlyMesh(path, "m");  // not assimp, for a damaged magic line
        for (const auto& t : mesh.triangles)
          for (auto v : t) EXPECT_LT(v, mesh.vertices.size());
        return true;
      } catch (const InputError&) {
        return false;
      }
    };
    ASSERT_TRUE(attempt(good));
    int loaded = 0;
    for (std::size_t keep = 0; keep < good.size(); ++keep) loaded += attempt(good.substr(0, keep));
    // Only a cut inside the last face's trailing whitespace can still read (ASCII).
    EXPECT_LE(loaded, 1);
    for (std::size_t at = 0; at < good.size(); ++at)
      for (unsigned char change : {0xffu, 0x00u, 0x80u, 0x01u}) {
        std::string bad = good;
        bad[at] = char(change == 0x80u || change == 0x01u ? bad[at] ^ change : change);
        attempt(bad);  // either way; what matters is that nothing else happens
      }
  }
}

}  // namespace
}  // namespace fieldray
