// VTK XML unstructured grids (`.vtu`): every <Piece> is appended to one mesh (point indices
// shifted), Points, Cells (connectivity, offsets = end of each cell, types) and the arrays of
// PointData and CellData. DataArray decoding lives in vtk_xml.cpp.
#include <cmath>

#include "fieldray/field/tet_mesh.h"
#include "fieldray/io/mesh/tet_mesh_files.h"
#include "vtk_xml.h"

namespace fieldray {

UnstructuredCells readVtu(const std::string& file, const std::string& jsonPath) {
  const vtk_xml::Document doc(file, jsonPath, "UnstructuredGrid");
  UnstructuredCells cells;
  cells.offsets.push_back(0);
  std::vector<UnstructuredCells::Array> arrays;
  bool first = true;
  for (pugi::xml_node piece : doc.dataset().children("Piece")) {
    const long long nPoints = piece.attribute("NumberOfPoints").as_llong(-1);
    const long long nCells = piece.attribute("NumberOfCells").as_llong(-1);
    if (nPoints < 0 || nCells < 0) doc.fail("<Piece> without NumberOfPoints and NumberOfCells");
    const pugi::xml_node points = vtk_xml::findArray(piece.child("Points"), "");
    if (!points) doc.fail("<Piece> without a Points DataArray");
    if (points.attribute("NumberOfComponents").as_int(1) != 3)
      doc.fail("Points must have 3 components");
    const auto xyz = doc.values(points, std::size_t(nPoints), true);
    const auto base = std::int64_t(cells.points.size());
    for (long long i = 0; i < nPoints; ++i)
      cells.points.emplace_back(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);

    const pugi::xml_node cellNode = piece.child("Cells");
    const pugi::xml_node conn = vtk_xml::findArray(cellNode, "connectivity");
    const pugi::xml_node offs = vtk_xml::findArray(cellNode, "offsets");
    const pugi::xml_node types = vtk_xml::findArray(cellNode, "types");
    if (!conn || !offs || !types) doc.fail("<Cells> needs connectivity, offsets and types");
    const auto ends = doc.values(offs, std::size_t(nCells), false);
    const auto kinds = doc.values(types, std::size_t(nCells), false);
    const double connLength = nCells ? ends.back() : 0;
    if (!(connLength >= 0 && connLength <= 1e10))
      doc.fail("offsets end at " + std::to_string(connLength));
    const auto ids = doc.values(conn, std::size_t(connLength), false);
    const auto connBase = std::int64_t(cells.connectivity.size());
    for (double id : ids) {
      if (!fitsCellIndex(id)) doc.fail("connectivity holds " + std::to_string(id));
      cells.connectivity.push_back(std::int64_t(id) + base);
    }
    double previous = 0;
    for (long long c = 0; c < nCells; ++c) {
      // Checked before the conversion below: a value past int64's range (found by fuzzing)
      // or NaN must be refused, not converted. Rising, and within the connectivity.
      if (!(ends[c] >= previous)) doc.fail("cell offsets decrease at cell " + std::to_string(c));
      if (!(ends[c] <= connLength))
        doc.fail("cell " + std::to_string(c) + "'s offset is past the connectivity's end");
      previous = ends[c];
      if (!(kinds[c] >= 0 && kinds[c] <= 255 && kinds[c] == std::floor(kinds[c])))
        doc.fail("cell " + std::to_string(c) + " has type " + std::to_string(kinds[c]) +
                 " (VTK cell types are 0 … 255)");
      cells.offsets.push_back(connBase + std::int64_t(ends[c]));
      cells.types.push_back(std::uint8_t(kinds[c]));
    }

    // Arrays: those of the first piece define the set; later pieces append to them.
    std::size_t k = 0;
    for (const char* section : {"PointData", "CellData"}) {
      const bool perCell = section[0] == 'C';
      for (pugi::xml_node a : piece.child(section).children("DataArray")) {
        const std::string name = a.attribute("Name").as_string();
        auto v = doc.values(a, std::size_t(perCell ? nCells : nPoints), false);
        if (first) {
          arrays.push_back(
              {name, perCell, std::move(v), a.attribute("NumberOfComponents").as_int(1)});
        } else {
          if (k >= arrays.size() || arrays[k].name != name)
            doc.fail("pieces carry different arrays");
          arrays[k].values.insert(arrays[k].values.end(), v.begin(), v.end());
        }
        ++k;
      }
    }
    first = false;
  }
  if (first) doc.fail("no <Piece> in the UnstructuredGrid");
  cells.arrays = std::move(arrays);
  return cells;
}

}  // namespace fieldray
