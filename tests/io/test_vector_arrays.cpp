// A data array of several components renders as each tuple's magnitude (io/tuple_magnitude.h),
// in every reader that meets one: legacy VTK (structured and unstructured), VTK XML (.vti,
// .vtu) and Gmsh; `info` lists the arrays of a structured file with their components.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "fem_util.h"
#include "fieldray/io/field_desc.h"
#include "fieldray/io/mesh/tet_mesh_files.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "test_util.h"

namespace fieldray {
namespace {

using test::TempDir;

/// The vector at a point, and its length: the truth every reader must give.
Vec3d velocity(const Vec3d& p) { return Vec3d(p.x() - 0.3, 2 * p.y(), -2 * p.z() + 0.5); }

std::string tuples(const std::vector<Vec3d>& points) {
  std::ostringstream s;
  s.precision(17);
  for (const Vec3d& p : points) {
    const Vec3d v = velocity(p);
    s << v.x() << " " << v.y() << " " << v.z() << "\n";
  }
  return s.str();
}

void expectMagnitudes(const UnstructuredCells& cells, const std::string& name,
                      const std::vector<Vec3d>& points) {
  for (const auto& a : cells.arrays) {
    if (a.name != name) continue;
    EXPECT_EQ(a.components, 3);
    ASSERT_EQ(a.values.size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      EXPECT_NEAR(a.values[i], velocity(points[i]).length(), 1e-12) << name << " " << i;
    return;
  }
  ADD_FAILURE() << "no array " << name;
}

TEST(VectorArrays, MeshReadersGiveTheMagnitude) {
  TempDir dir;
  const test::FemMesh m =
      test::kuhnMesh({2, 1, 1}, 0.5, Vec3d(0, 0, 0), [](const Vec3d& p) { return p.x(); });
  // Legacy VTK: a VECTORS section after the scalars.
  test::writeText(dir.file("m.vtk"),
                  test::legacyVtk(m, false) + "VECTORS vel double\n" + tuples(m.points));
  expectMagnitudes(readMeshCells(dir.file("m.vtk"), "field"), "vel", m.points);
  // VTU: a point DataArray of three components.
  std::string vtu = test::vtu(m, test::VtuMode::Ascii);
  const std::string extra =
      "<DataArray type=\"Float64\" Name=\"vel\" NumberOfComponents=\"3\" "
      "format=\"ascii\">" +
      tuples(m.points) + "</DataArray>\n</PointData>";
  vtu.replace(vtu.find("</PointData>"), 12, extra);
  test::writeText(dir.file("m.vtu"), vtu);
  expectMagnitudes(readMeshCells(dir.file("m.vtu"), "field"), "vel", m.points);
  // Gmsh: NodeData with three components a node.
  std::ostringstream node;
  node.precision(17);
  node << "$NodeData\n1\n\"vel\"\n1\n0.0\n3\n0\n3\n" << m.points.size() << "\n";
  for (std::size_t i = 0; i < m.points.size(); ++i) {
    const Vec3d v = velocity(m.points[i]);
    node << 10 + i << " " << v.x() << " " << v.y() << " " << v.z() << "\n";
  }
  node << "$EndNodeData\n";
  test::writeText(dir.file("m.msh"), test::gmsh(m, false) + node.str());
  expectMagnitudes(readMeshCells(dir.file("m.msh"), "field"), "vel", m.points);
}

TEST(VectorArrays, StructuredFilesRenderTheMagnitudeAndListTheirArrays) {
  TempDir dir;
  const int nx = 3, ny = 4, nz = 2;
  std::vector<Vec3d> points;
  std::string scalars;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        points.emplace_back(i, j, k);
        scalars += std::to_string(i + j) + "\n";
      }
  const std::string head =
      "# vtk DataFile Version 3.0\nv\nASCII\nDATASET STRUCTURED_POINTS\n"
      "DIMENSIONS 3 4 2\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 24\n";
  test::writeText(dir.file("g.vtk"), head + "SCALARS s float\nLOOKUP_TABLE default\n" + scalars +
                                         "VECTORS vel double\n" + tuples(points) +
                                         "SCALARS v3 double 3\nLOOKUP_TABLE default\n" +
                                         tuples(points));
  FieldDesc d;
  d.file = dir.file("g.vtk");
  for (const char* name : {"vel", "v3"}) {
    d.array = name;
    const GridField g = loadVtkField(d);
    for (std::size_t i = 0; i < points.size(); ++i)
      EXPECT_NEAR(g.samples.data()[i], velocity(points[i]).length(), 1e-5) << name << " " << i;
  }
  d.array.clear();
  const auto arrays = listVtkFieldArrays(d);
  ASSERT_EQ(arrays.size(), 3u);
  EXPECT_EQ(arrays[0].name, "s");
  EXPECT_EQ(arrays[0].components, 1);
  EXPECT_EQ(arrays[0].hi, 5);
  EXPECT_EQ(arrays[1].name, "vel");
  EXPECT_EQ(arrays[1].components, 3);
  EXPECT_EQ(arrays[2].components, 3);
  // `info` says which renders and how.
  const std::string out = test::infoOf(dir, d.file);
  EXPECT_NE(out.find("\"vel\": point data, 3 components (its magnitude renders)"),
            std::string::npos)
      << out;

  // VTK XML image data: a three-component array renders as its magnitude too.
  const std::string vti =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\">\n"
      "<ImageData WholeExtent=\"0 2 0 3 0 1\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n"
      "<Piece Extent=\"0 2 0 3 0 1\"><PointData>"
      "<DataArray type=\"Float64\" Name=\"vel\" NumberOfComponents=\"3\" format=\"ascii\">" +
      tuples(points) + "</DataArray></PointData></Piece>\n</ImageData>\n</VTKFile>\n";
  test::writeText(dir.file("g.vti"), vti);
  d.file = dir.file("g.vti");
  const GridField x = loadVtiField(d);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR(x.samples.data()[i], velocity(points[i]).length(), 1e-5) << i;
  const auto xml = listVtiFieldArrays(d);
  ASSERT_EQ(xml.size(), 1u);
  EXPECT_EQ(xml[0].components, 3);
  EXPECT_NEAR(xml[0].hi, velocity(Vec3d(2, 3, 1)).length(), 1e-9);  // the longest
}

}  // namespace
}  // namespace fieldray
