// Volume readers against the same data written as raw by the test.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <fstream>
#include <limits>

#include "fem_util.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "segy_util.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::TempDir;
using test::writeSegy;

float sampleValue(int i, int j, int k) { return float(100 * std::sin(0.3 * i) + 7 * j - 3 * k); }

FieldDesc rawDesc(const std::string& file, int nx, int ny, int nz) {
  FieldDesc d;
  d.type = FieldDesc::Type::Raw;
  d.file = file;
  d.dims = {nx, ny, nz};
  d.sampleType = SampleType::Float32;
  return d;
}

FieldDesc nrrdDesc(const std::string& file) {
  FieldDesc d;
  d.type = FieldDesc::Type::Nrrd;
  d.file = file;
  return d;
}

void expectSameSamples(const GridField& a, const GridField& b) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  EXPECT_EQ(std::memcmp(a.samples.data(), b.samples.data(), a.samples.size() * sizeof(float)), 0);
  EXPECT_EQ(a.extentMax, b.extentMax);
  EXPECT_DOUBLE_EQ(a.valueRange.lo, b.valueRange.lo);
  EXPECT_DOUBLE_EQ(a.valueRange.hi, b.valueRange.hi);
}

TEST(Nrrd, AttachedBigEndianInt16WithSpacings) {
  TempDir dir;
  const int nx = 5, ny = 4, nz = 3;
  std::string bytes;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const auto v = std::int16_t(std::lround(sampleValue(i, j, k)));
        bytes.push_back(char((v >> 8) & 0xff));
        bytes.push_back(char(v & 0xff));
      }
  test::writeText(dir.file("a.nrrd"),
                  "NRRD0004\ntype: short\ndimension: 3\nsizes: 5 4 3\nspacings: 0.5 2 1.25\n"
                  "endian: big\nencoding: raw\n\n" +
                      bytes);
  test::writeRawFloat(dir.file("a.raw"), nx, ny, nz,
                      [](int i, int j, int k) { return std::lround(sampleValue(i, j, k)); });
  const GridField nrrd = loadNrrdField(nrrdDesc(dir.file("a.nrrd")));
  expectSameSamples(nrrd, loadRawField(rawDesc(dir.file("a.raw"), nx, ny, nz)));
  EXPECT_DOUBLE_EQ(nrrd.worldFromIndex.linear(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(nrrd.worldFromIndex.linear(1, 1), 2);
  EXPECT_DOUBLE_EQ(nrrd.worldFromIndex.linear(2, 2), 1.25);
}

TEST(Raw, Float64BeyondFloat32SaturatesRatherThanReadingAsNonFinite) {
  // A finite float64 1e300 was cast to +inf and then read as "no finite sample".
  TempDir dir;
  std::vector<double> values(8, 1e300);
  values[0] = 1, values[1] = -1e300, values[2] = INFINITY;
  {
    std::ofstream out(dir.file("d.raw"), std::ios::binary);
    out.write(reinterpret_cast<const char*>(values.data()), std::streamsize(8 * sizeof(double)));
  }
  FieldDesc d = rawDesc(dir.file("d.raw"), 2, 2, 2);
  d.sampleType = SampleType::Float64;
  const GridField f = loadRawField(d);
  EXPECT_EQ(f.valueRange.lo, -std::numeric_limits<float>::max());
  EXPECT_EQ(f.valueRange.hi, std::numeric_limits<float>::max());
  EXPECT_EQ(f.info.nonFinite, 1u) << "only the file's own inf";
  EXPECT_EQ(f.samples.data()[3], std::numeric_limits<float>::max());
}

TEST(Nrrd, DetachedMultiFileAndGzipWithSpaceDirections) {
  TempDir dir;
  const int nx = 6, ny = 5, nz = 4;
  for (int k = 0; k < nz; ++k)
    test::writeRawFloat(dir.file("slice." + std::to_string(k + 1)), nx, ny, 1,
                        [&](int i, int j, int) { return sampleValue(i, j, k); });
  test::writeText(
      dir.file("m.nhdr"),
      "NRRD0004\ntype: float\ndimension: 3\nsizes: 6 5 4\nendian: little\nencoding: raw\n"
      "space: right-anterior-superior\nspace directions: (0,0.5,0) (1,0,0) (0,0,2)\n"
      "space origin: (10,20,30)\ndata file: slice.%d 1 4 1\n");
  test::writeRawFloat(dir.file("m.raw"), nx, ny, nz, sampleValue);
  const GridField multi = loadNrrdField(nrrdDesc(dir.file("m.nhdr")));
  expectSameSamples(multi, loadRawField(rawDesc(dir.file("m.raw"), nx, ny, nz)));
  const Vec3d p = multi.worldFromIndex.apply(Vec3d(1, 2, 3));
  EXPECT_EQ(p, Vec3d(10 + 2, 20 + 0.5, 30 + 6));

  // The same data gzip-compressed in one detached file.
  std::ifstream in(dir.file("m.raw"), std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(in)), {});
  gzFile gz = gzopen(dir.file("g.raw.gz").c_str(), "wb");
  gzwrite(gz, raw.data(), unsigned(raw.size()));
  gzclose(gz);
  test::writeText(
      dir.file("g.nhdr"),
      "NRRD0004\ntype: float\ndimension: 3\nsizes: 6 5 4\nendian: little\nencoding: gzip\n"
      "data file: g.raw.gz\n");
  expectSameSamples(loadNrrdField(nrrdDesc(dir.file("g.nhdr"))), multi);
}

TEST(Nrrd, MalformedFilesAreRefusedBeforeAllocating) {
  TempDir dir;
  auto expectError = [&](const std::string& name, const std::string& text,
                         const std::string& mention) {
    test::writeText(dir.file(name), text);
    try {
      loadNrrdField(nrrdDesc(dir.file(name)));
      ADD_FAILURE() << name << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(mention), std::string::npos) << e.what();
    }
  };
  expectError("huge.nrrd",
              "NRRD0004\ntype: double\ndimension: 3\nsizes: 100000 100000 100000\nendian: "
              "little\nencoding: raw\n\n",
              "exceeds the limit");
  expectError(
      "short.nrrd",
      "NRRD0004\ntype: float\ndimension: 3\nsizes: 10 10 10\nendian: little\nencoding: raw\n\n1234",
      "claims 4000 bytes");
  expectError("junk.nrrd", "this is no nrrd", "cannot read NRRD");
  expectError("twod.nrrd",
              "NRRD0004\ntype: float\ndimension: 2\nsizes: 2 2\nendian: little\nencoding: "
              "raw\n\n0123456789abcdef",
              "2 axes");
  expectError("missing.nhdr",
              "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: "
              "raw\ndata file: nothere.raw\n",
              "nothere");
  // Headers that crashed teem or fieldray's printf of the name format.
  const std::string head =
      "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n";
  for (const char* format : {"s.%s", "s.%n", "s.%d%d", "s.%123d", "s.%"})
    expectError("fmt.nhdr", head + "data file: " + format + " 1 2 1\n", "data file:");
  expectError("long.nhdr", head + "content: " + std::string(1300, 'x') + "\n", "longer than");
}

TEST(RealData, HeadsqLoadsWithItsDimsAndRange) {
  const std::string head = test::sharedData("dense/headsq/quarter.nhdr");
  if (head.empty()) GTEST_SKIP() << "../shared/data is absent";
  const GridField f = loadNrrdField(nrrdDesc(head));
  EXPECT_EQ(f.samples.nx(), 64);
  EXPECT_EQ(f.samples.ny(), 64);
  EXPECT_EQ(f.samples.nz(), 93);
  EXPECT_DOUBLE_EQ(f.valueRange.lo, 0);
  EXPECT_NEAR(f.valueRange.hi, 3700, 300);  // SOURCES.md: values 0..3700
  EXPECT_DOUBLE_EQ(f.worldFromIndex.linear(0, 0), 3.2);
  EXPECT_DOUBLE_EQ(f.worldFromIndex.linear(2, 2), 1.5);
}

/// A .vti of sampleValue over extent [2, 2+nx) × [0, ny) × [1, 1+nz), split in two pieces
/// along z, Float32 point data "density" (plus a decoy array first), in the given encoding.
std::string vti(int nx, int ny, int nz, const std::string& format, bool zlib) {
  auto u32 = [](std::uint32_t x) { return std::string(reinterpret_cast<const char*>(&x), 4); };
  std::string appended;
  auto piece = [&](int z0, int z1) {
    std::string bytes, ascii;
    for (int k = z0; k < z1; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const float v = sampleValue(i, j, k);
          bytes.append(reinterpret_cast<const char*>(&v), 4);
          ascii += std::to_string(v) + " ";
        }
    std::string body;
    if (format == "ascii") {
      body = "format=\"ascii\">" + ascii + "</DataArray>";
    } else if (format == "appended") {
      body = "format=\"appended\" offset=\"" + std::to_string(appended.size()) + "\"/>";
      appended += u32(std::uint32_t(bytes.size())) + bytes;
    } else if (zlib) {
      uLongf size = compressBound(uLong(bytes.size()));
      std::string z(size, '\0');
      compress(reinterpret_cast<Bytef*>(&z[0]), &size, reinterpret_cast<const Bytef*>(bytes.data()),
               uLong(bytes.size()));
      z.resize(size);
      body = "format=\"binary\">" +
             test::base64(u32(1) + u32(std::uint32_t(bytes.size())) + u32(0) +
                          u32(std::uint32_t(size))) +
             test::base64(z) + "</DataArray>";
    } else {
      body = "format=\"binary\">" + test::base64(u32(std::uint32_t(bytes.size())) + bytes) +
             "</DataArray>";
    }
    return "<Piece Extent=\"2 " + std::to_string(1 + nx) + " 0 " + std::to_string(ny - 1) + " " +
           std::to_string(1 + z0) + " " + std::to_string(z1) +
           "\"><PointData Scalars=\"density\"><DataArray type=\"Float32\" Name=\"other\" "
           "format=\"ascii\">" +
           std::string(std::size_t(nx * ny * (z1 - z0)), '1').replace(0, 0, "") +
           "</DataArray>"
           "<DataArray type=\"Float32\" Name=\"density\" " +
           body + "</PointData></Piece>\n";
  };
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt32\"";
  if (zlib) out += " compressor=\"vtkZLibDataCompressor\"";
  out += "><ImageData WholeExtent=\"2 " + std::to_string(1 + nx) + " 0 " + std::to_string(ny - 1) +
         " 1 " + std::to_string(nz) + "\" Origin=\"10 20 30\" Spacing=\"0.5 2 1.25\">\n";
  out += piece(0, nz / 2) + piece(nz / 2, nz) + "</ImageData>\n";
  if (!appended.empty()) out += "<AppendedData encoding=\"raw\">_" + appended + "</AppendedData>\n";
  return out + "</VTKFile>\n";
}

TEST(Vti, EveryEncodingReadsLikeRaw) {
  TempDir dir;
  const int nx = 6, ny = 4, nz = 5;
  test::writeRawFloat(dir.file("a.raw"), nx, ny, nz, sampleValue);
  const GridField raw = loadRawField(rawDesc(dir.file("a.raw"), nx, ny, nz));
  for (const auto& [format, zlib] : std::vector<std::pair<std::string, bool>>{
           {"binary", false}, {"binary", true}, {"appended", false}}) {
    test::writeText(dir.file("a.vti"), vti(nx, ny, nz, format, zlib));
    FieldDesc d;
    d.type = FieldDesc::Type::Vti;
    d.file = dir.file("a.vti");
    const GridField f = loadVtiField(d);
    expectSameSamples(f, raw);
    // Index (0,0,0) is extent index (2, 0, 1): world origin + spacing ∘ (2, 0, 1).
    EXPECT_EQ(f.worldFromIndex.offset, Vec3d(11, 20, 31.25)) << format;
    EXPECT_DOUBLE_EQ(f.worldFromIndex.linear(1, 1), 2);
  }
  // ASCII (decimal text) matches to the printed precision.
  test::writeText(dir.file("b.vti"), vti(nx, ny, nz, "ascii", false));
  FieldDesc d;
  d.file = dir.file("b.vti");
  const GridField f = loadVtiField(d);
  for (std::size_t i = 0; i < f.samples.size(); ++i)
    EXPECT_NEAR(f.samples.data()[i], raw.samples.data()[i], 1e-4);
  // Asking for a missing array, or a truncated file: InputError naming the file.
  d.array = "missing";
  EXPECT_THROW(loadVtiField(d), InputError);
  const std::string whole = vti(nx, ny, nz, "binary", true);
  test::writeText(dir.file("c.vti"), whole.substr(0, whole.size() - 200));
  d.file = dir.file("c.vti");
  d.array.clear();
  EXPECT_THROW(loadVtiField(d), InputError);
}

}  // namespace
}  // namespace fieldray

namespace fieldray {
namespace {

std::string vtkHeader(const char* encoding, int nx, int ny, int nz, const std::string& arrays) {
  return std::string("# vtk DataFile Version 3.0\ntest\n") + encoding +
         "\nDATASET STRUCTURED_POINTS\nDIMENSIONS " + std::to_string(nx) + " " +
         std::to_string(ny) + " " + std::to_string(nz) +
         "\nSPACING 0.5 1 2\nORIGIN 1 2 3\nPOINT_DATA " + std::to_string(nx * ny * nz) + "\n" +
         arrays;
}

TEST(Vtk, AsciiAndBinaryMatchRawByName) {
  TempDir dir;
  const int nx = 4, ny = 3, nz = 5;
  std::string ascii, binary, skipped;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const float v = sampleValue(i, j, k);
        ascii += std::to_string(v) + "\n";
        unsigned char b[4];
        std::memcpy(b, &v, 4);
        for (int c = 3; c >= 0; --c) binary.push_back(char(b[c]));  // big-endian
        skipped += "\x01\x02";
      }
  test::writeText(
      dir.file("a.vtk"),
      vtkHeader("ASCII", nx, ny, nz, "SCALARS density float\nLOOKUP_TABLE default\n" + ascii));
  test::writeText(dir.file("b.vtk"),
                  vtkHeader("BINARY", nx, ny, nz,
                            "SCALARS other short\nLOOKUP_TABLE default\n" + skipped +
                                "\nSCALARS density float 1\nLOOKUP_TABLE default\n" + binary));
  test::writeText(dir.file("a.txt"), ascii);
  test::writeRawFloat(dir.file("r.raw"), nx, ny, nz, [](int i, int j, int k) {
    return std::stof(std::to_string(sampleValue(i, j, k)));
  });
  FieldDesc d;
  d.file = dir.file("a.vtk");
  const GridField a = loadVtkField(d);
  expectSameSamples(a, loadRawField(rawDesc(dir.file("r.raw"), nx, ny, nz)));
  EXPECT_EQ(a.worldFromIndex.apply(Vec3d(1, 1, 1)), Vec3d(1.5, 3, 5));
  d.file = dir.file("b.vtk");
  d.array = "density";
  test::writeRawFloat(dir.file("r2.raw"), nx, ny, nz, sampleValue);
  expectSameSamples(loadVtkField(d), loadRawField(rawDesc(dir.file("r2.raw"), nx, ny, nz)));
  d.array = "nope";
  EXPECT_THROW(loadVtkField(d), InputError);
  // Truncated binary payload, wrong counts, not VTK.
  test::writeText(dir.file("t.vtk"), vtkHeader("BINARY", nx, ny, nz,
                                               "SCALARS density float\nLOOKUP_TABLE default\n" +
                                                   binary.substr(0, 20)));
  d.file = dir.file("t.vtk");
  d.array.clear();
  EXPECT_THROW(loadVtkField(d), InputError);
  test::writeText(
      dir.file("c.vtk"),
      vtkHeader("ASCII", nx, ny, 9, "SCALARS density float\nLOOKUP_TABLE default\n" + ascii));
  d.file = dir.file("c.vtk");
  EXPECT_THROW(loadVtkField(d), InputError);
  d.file = dir.file("a.txt");
  EXPECT_THROW(loadVtkField(d), InputError);
}

TEST(RealData, IronProteinLoads) {
  const std::string iron = test::sharedData("dense/ironProt.vtk");
  if (iron.empty()) GTEST_SKIP() << "../shared/data is absent";
  FieldDesc d;
  d.file = iron;
  const GridField f = loadVtkField(d);
  EXPECT_EQ(f.samples.nx(), 68);
  EXPECT_EQ(f.samples.nz(), 68);
  EXPECT_GE(f.valueRange.lo, 0);
  EXPECT_LE(f.valueRange.hi, 255);
}

}  // namespace
}  // namespace fieldray

namespace fieldray {
namespace {

TEST(Segy, WrittenCubeMatchesRawWithAxesCrosslineInlineSample) {
  TempDir dir;
  auto value = [](int xl, int il, int k) { return float(std::sin(0.7 * k) * (1 + xl) - 0.5 * il); };
  writeSegy(dir.file("c.sgy"), 4, 3, 6, value);
  test::writeRawFloat(dir.file("c.raw"), 3, 4, 6,
                      [&](int i, int j, int k) { return value(i, j, k); });
  FieldDesc d;
  d.file = dir.file("c.sgy");
  const GridField segy = loadSegyField(d);
  expectSameSamples(segy, loadRawField(rawDesc(dir.file("c.raw"), 3, 4, 6)));
  d.value = FieldDesc::Value::Abs;
  const GridField abs = loadSegyField(d);
  for (std::size_t i = 0; i < abs.samples.size(); ++i)
    ASSERT_EQ(abs.samples.data()[i], std::abs(segy.samples.data()[i]));
  // Truncated: not a whole number of traces.
  std::ifstream in(dir.file("c.sgy"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  test::writeText(dir.file("t.sgy"), bytes.substr(0, bytes.size() - 7));
  d.file = dir.file("t.sgy");
  EXPECT_THROW(loadSegyField(d), InputError);
  test::writeText(dir.file("j.sgy"), "junk");
  d.file = dir.file("j.sgy");
  EXPECT_THROW(loadSegyField(d), InputError);
}

TEST(Segy, TheSpacingIsTheHeadersBinsAndSampleInterval) {
  // A survey rotated by 30°: inline steps of 25 m, crossline steps of 12.5 m, positions in
  // centimetres (scalar −100), 4 ms samples; the lattice is crossline, inline, sample.
  TempDir dir;
  auto value = [](int xl, int il, int k) { return float(xl + il + k); };
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  writeSegy(dir.file("r.sgy"), 5, 4, 6, value, [&](int il, int xl) {
    const double x = 600000 + il * 25 * c - xl * 12.5 * s,
                 y = 6000000 + il * 25 * s + xl * 12.5 * c;
    return test::TracePosition{std::int32_t(std::lround(x * 100)),
                               std::int32_t(std::lround(y * 100)), -100};
  });
  FieldDesc d;
  d.file = dir.file("r.sgy");
  const Vec3d step = loadSegyField(d).worldFromIndex.apply(Vec3d(1, 1, 1));
  // (positions rounded to a centimetre: a bin within 1 cm over the 3 or 4 steps it spans)
  EXPECT_NEAR(step.x(), 12.5, 5e-3);
  EXPECT_NEAR(step.y(), 25, 5e-3);
  EXPECT_NEAR(step.z(), 4, 1e-12);
  const SegyGeometry g = readSegyGeometry(d);
  ASSERT_TRUE(g.headerSpacing);
  EXPECT_NEAR(g.binInline, 25, 5e-3);
  // The scene's field.spacing wins; headers without coordinates leave the lattice's 1, 1, 1.
  d.spacing = Vec3d(3, 3, 1);
  d.spacingGiven = true;
  EXPECT_EQ(loadSegyField(d).worldFromIndex.apply(Vec3d(1, 1, 1)), Vec3d(3, 3, 1));
  writeSegy(dir.file("n.sgy"), 5, 4, 6, value);
  FieldDesc plain;
  plain.file = dir.file("n.sgy");
  EXPECT_EQ(loadSegyField(plain).worldFromIndex.apply(Vec3d(1, 1, 1)), Vec3d(1, 1, 1));
  EXPECT_FALSE(readSegyGeometry(plain).headerSpacing);
  // Damaged coordinates (bins of 2000 km against 4 ms samples, a ratio no survey has) would
  // make the lattice step so fine a render never ends: the lattice keeps 1, 1, 1 (a fuzzer's
  // file took over 10 s at 6×6 pixels).
  writeSegy(dir.file("d.sgy"), 5, 4, 6, value, [](int il, int xl) {
    return test::TracePosition{2000000 * xl, 2000000 * il, 1};
  });
  plain.file = dir.file("d.sgy");
  EXPECT_EQ(loadSegyField(plain).worldFromIndex.apply(Vec3d(1, 1, 1)), Vec3d(1, 1, 1));
}

TEST(Segy, ACubeWhoseLinesTurnAsEastAndNorthIsTurnedRightHanded) {
  // Crosslines east, inlines north (F3's layout): (crossline, inline, time down) is a
  // left-handed frame, any view of which is the survey's mirror image; the samples then run
  // along −z (the world is east, north, elevation: z-up). Turning the other way, the lattice
  // stays as it is (depth-down).
  TempDir dir;
  auto value = [](int xl, int il, int k) { return float(xl + 2 * il + 3 * k); };
  for (const int turn : {1, -1}) {
    writeSegy(dir.file("t.sgy"), 5, 4, 6, value, [&](int il, int xl) {
      return test::TracePosition{600000 + 25 * xl, 6000000 + turn * 25 * il + 1, 1};
    });
    FieldDesc d;
    d.file = dir.file("t.sgy");
    const GridField field = loadSegyField(d);
    const Mat3d& m = field.worldFromIndex.linear;
    EXPECT_EQ(Vec3d(m(0, 0), m(1, 1), m(2, 2)), Vec3d(25, 25, turn > 0 ? -4 : 4)) << turn;
    EXPECT_EQ(field.info.frame, turn > 0 ? WorldFrame::ZUp : WorldFrame::DepthDown);
    EXPECT_EQ(field.info.name, "amplitude");
  }
}

TEST(Segy, EnvelopeOfACosineIsItsAmplitude) {
  // A cosine with a whole number of periods per trace: its analytic signal is A·e^{iωk}, so
  // the envelope is A at every sample, for odd and even trace lengths; a phase shift
  // (a sine) does not change it.
  TempDir dir;
  for (int n : {48, 49}) {
    static int samples;
    samples = n;
    auto value = [](int xl, int il, int k) {
      const double a = 1 + xl + 2 * il, w = 2 * M_PI * 5 / samples;
      return float(xl % 2 ? a * std::cos(w * k) : a * std::sin(w * k));
    };
    writeSegy(dir.file("e.sgy"), 3, 2, n, value);
    FieldDesc d;
    d.file = dir.file("e.sgy");
    d.value = FieldDesc::Value::Envelope;
    const GridField e = loadSegyField(d);
    for (int il = 0; il < 3; ++il)
      for (int xl = 0; xl < 2; ++xl)
        for (int k = 0; k < n; ++k)
          ASSERT_NEAR(e.samples.at(xl, il, k), 1 + xl + 2 * il, 1e-5) << n << " " << k;
  }
}

TEST(RealData, F3CubeReadsIdenticallyFromInt16AndIeeeFloat) {
  const std::string a = test::sharedData("seismic/f3.sgy"),
                    b = test::sharedData("seismic/f3_Format5msb_ieeefloat.sgy");
  if (a.empty() || b.empty()) GTEST_SKIP() << "../shared/data is absent";
  FieldDesc d;
  d.file = a;
  const GridField fa = loadSegyField(d);
  d.file = b;
  const GridField fb = loadSegyField(d);
  EXPECT_EQ(fa.samples.nx(), 18);  // crosslines 875-892
  EXPECT_EQ(fa.samples.ny(), 23);  // inlines 111-133
  EXPECT_EQ(fa.samples.nz(), 75);
  expectSameSamples(fa, fb);
}

}  // namespace
}  // namespace fieldray

namespace fieldray {
namespace {

// Headers claiming 1000³ samples in a few hundred bytes are refused before the lattice is
// allocated (they reached 3.85 GB before).
TEST(Vtk, HeadersClaimingMoreThanTheFileAreRefusedBeforeAllocating) {
  TempDir dir;
  test::writeText(dir.file("big.vtk"),
                  "# vtk DataFile Version 3.0\nbig\nASCII\nDATASET STRUCTURED_POINTS\n"
                  "DIMENSIONS 1000 1000 1000\nSPACING 1 1 1\nORIGIN 0 0 0\n"
                  "POINT_DATA 1000000000\nSCALARS v float 1\nLOOKUP_TABLE default\n0 1 2\n");
  FieldDesc d;
  d.file = dir.file("big.vtk");
  try {
    loadVtkField(d);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ends before"), std::string::npos) << e.what();
  }
  test::writeText(dir.file("big.vti"),
                  "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\">"
                  "<ImageData WholeExtent=\"0 999 0 999 0 999\" Origin=\"0 0 0\" "
                  "Spacing=\"1 1 1\"><Piece Extent=\"0 999 0 999 0 999\"><PointData>"
                  "<DataArray type=\"Float32\" Name=\"v\" format=\"ascii\">0 1</DataArray>"
                  "</PointData></Piece></ImageData></VTKFile>\n");
  d.file = dir.file("big.vti");
  try {
    loadVtiField(d);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot hold"), std::string::npos) << e.what();
  }
}

TEST(Mhd, DetachedAndLocalDataMatchRaw) {
  TempDir dir;
  const int nx = 5, ny = 3, nz = 4;
  test::writeRawFloat(dir.file("d.raw"), nx, ny, nz, sampleValue);
  test::writeText(dir.file("d.mhd"),
                  "ObjectType = Image\nNDims = 3\nDimSize = 5 3 4\nElementSpacing = 0.5 1 2\n"
                  "Offset = 1 2 3\nElementType = MET_FLOAT\nBinaryData = True\n"
                  "BinaryDataByteOrderMSB = False\nElementDataFile = d.raw\n");
  FieldDesc d;
  d.file = dir.file("d.mhd");
  const GridField mhd = loadMhdField(d);
  expectSameSamples(mhd, loadRawField(rawDesc(dir.file("d.raw"), nx, ny, nz)));
  EXPECT_EQ(mhd.worldFromIndex.apply(Vec3d(1, 1, 1)), Vec3d(1.5, 3, 5));
  EXPECT_EQ(mhd.info.frame, WorldFrame::Unknown);  // no orientation stated
  // TransformMatrix: its first three numbers are where i points (ITK's order); a flip of i
  // (the header that once rendered as the mirror image) moves sample (1, 0, 0) to −x.
  test::writeText(dir.file("f.mhd"),
                  "NDims = 3\nDimSize = 5 3 4\nElementSpacing = 0.5 1 2\nOffset = 1 2 3\n"
                  "TransformMatrix = -1 0 0 0 0 1 0 1 0\nElementType = MET_FLOAT\n"
                  "ElementDataFile = d.raw\n");
  d.file = dir.file("f.mhd");
  const GridField flipped = loadMhdField(d);
  expectSameSamples(flipped, mhd);
  EXPECT_EQ(flipped.worldFromIndex.apply(Vec3d(1, 0, 0)), Vec3d(0.5, 2, 3));
  EXPECT_EQ(flipped.worldFromIndex.apply(Vec3d(0, 1, 0)), Vec3d(1, 2, 4));
  EXPECT_EQ(flipped.worldFromIndex.apply(Vec3d(0, 0, 1)), Vec3d(1, 4, 3));
  EXPECT_EQ(flipped.info.frame, WorldFrame::LPS);
  // AnatomicalOrientation without a matrix: "LPI" is i from left to right (−x), j from
  // posterior to anterior (−y), k from inferior to superior (+z).
  test::writeText(dir.file("o.mhd"),
                  "NDims = 3\nDimSize = 5 3 4\nAnatomicalOrientation = LPI\nElementType = "
                  "MET_FLOAT\nElementDataFile = d.raw\n");
  d.file = dir.file("o.mhd");
  const GridField oriented = loadMhdField(d);
  EXPECT_EQ(oriented.worldFromIndex.applyLinear(Vec3d(1, 1, 1)), Vec3d(-1, -1, 1));
  for (const char* bad : {"TransformMatrix = 1 0 0 1 0 0 0 0 1", "TransformMatrix = 1 0 0",
                          "AnatomicalOrientation = RRI", "TransformMatrix = 1 0 0 0 1 0 0 0 nan"}) {
    test::writeText(dir.file("b.mhd"), std::string("NDims = 3\nDimSize = 5 3 4\n") + bad +
                                           "\nElementType = MET_FLOAT\nElementDataFile = d.raw\n");
    d.file = dir.file("b.mhd");
    EXPECT_THROW(loadMhdField(d), InputError) << bad;
  }
  d.file = dir.file("d.mhd");
  std::ifstream in(dir.file("d.raw"), std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const std::string header =
      "ObjectType = Image\nNDims = 3\nDimSize = 5 3 4\nElementType = MET_FLOAT\nElementDataFile = "
      "LOCAL\n";
  test::writeText(dir.file("l.mha"), header + bytes);
  d.file = dir.file("l.mha");
  expectSameSamples(loadMhdField(d), mhd);
  test::writeText(dir.file("t.mha"), header + bytes.substr(10));
  d.file = dir.file("t.mha");
  EXPECT_THROW(loadMhdField(d), InputError);  // truncated payload
  // CompressedData = True: one zlib stream, LOCAL and detached.
  uLongf size = compressBound(uLong(bytes.size()));
  std::string z(size, '\0');
  compress(reinterpret_cast<Bytef*>(&z[0]), &size, reinterpret_cast<const Bytef*>(bytes.data()),
           uLong(bytes.size()));
  z.resize(size);
  const std::string zheader =
      "NDims = 3\nDimSize = 5 3 4\nElementType = MET_FLOAT\nCompressedData = "
      "True\nCompressedDataSize = " +
      std::to_string(size) + "\n";
  test::writeText(dir.file("z.mha"), zheader + "ElementDataFile = LOCAL\n" + z);
  d.file = dir.file("z.mha");
  expectSameSamples(loadMhdField(d), mhd);
  test::writeText(dir.file("z.zraw"), z);
  test::writeText(dir.file("z.mhd"), zheader + "ElementDataFile = z.zraw\n");
  d.file = dir.file("z.mhd");
  expectSameSamples(loadMhdField(d), mhd);
  // Truncated, or claiming far more samples than the stream can hold: refused.
  test::writeText(dir.file("zt.mha"),
                  zheader + "ElementDataFile = LOCAL\n" + z.substr(0, z.size() / 2));
  d.file = dir.file("zt.mha");
  EXPECT_THROW(loadMhdField(d), InputError);
  test::writeText(dir.file("zb.mha"),
                  "NDims = 3\nDimSize = 5000 3000 4000\nElementType = MET_FLOAT\nCompressedData = "
                  "True\nElementDataFile = LOCAL\n" +
                      z);
  d.file = dir.file("zb.mha");
  EXPECT_THROW(loadMhdField(d), InputError);
  // uint8 samples count as samples, not bytes: 1200³ passes the old byte check (1.7 GB of
  // 12 GB) and, with 2 MB of stream, the zlib ratio check; it must be refused before both.
  test::writeText(dir.file("u8.mha"),
                  "NDims = 3\nDimSize = 1200 1200 1200\nElementType = MET_UCHAR\nCompressedData = "
                  "True\nElementDataFile = LOCAL\n" +
                      std::string(2 << 20, 'x'));
  d.file = dir.file("u8.mha");
  try {
    loadMhdField(d);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exceeds the limit"), std::string::npos) << e.what();
  }
  // A stream inflated through the chunked loop still matches (and the end is found).
  std::string zz = z + "trailing";
  test::writeText(dir.file("zz.mha"), zheader + "ElementDataFile = LOCAL\n" + zz);
  d.file = dir.file("zz.mha");
  expectSameSamples(loadMhdField(d), mhd);
}

}  // namespace
}  // namespace fieldray
