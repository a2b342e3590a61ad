// VTK XML image data (`.vti`): WholeExtent, Origin, Spacing and the optional Direction matrix,
// point data in one or more pieces (each covering its own Extent), arrays decoded by
// vtk_xml.cpp (ascii, base64, zlib, appended). Index (i, j, k) of the whole extent sits at
// Origin + Direction · (Spacing ∘ (i, j, k)), i from the extent's first value.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "fieldray/io/volume/field_loaders.h"
#include "vtk_xml.h"

namespace fieldray {
namespace {

template <std::size_t N>
bool parseNumbers(const char* text, double (&out)[N]) {
  std::istringstream in(text);
  for (double& v : out)
    if (!(in >> v)) return false;
  return true;
}

}  // namespace

GridField loadVtiField(const FieldDesc& desc) {
  const vtk_xml::Document doc(desc.file, desc.path + ".file", "ImageData");
  const pugi::xml_node image = doc.dataset();
  double whole[6], origin[3] = {0, 0, 0}, spacing[3] = {1, 1, 1};
  double direction[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  // Extents are integers a long long holds (a cast of anything else is undefined).
  auto integers = [](const double* v) {
    return std::all_of(v, v + 6, [](double x) { return std::abs(x) < 1e9 && x == std::floor(x); });
  };
  if (!parseNumbers(image.attribute("WholeExtent").as_string(), whole) || !integers(whole))
    doc.fail("ImageData needs WholeExtent (6 integers)");
  if (image.attribute("Origin") && !parseNumbers(image.attribute("Origin").as_string(), origin))
    doc.fail("malformed Origin");
  if (image.attribute("Spacing") && !parseNumbers(image.attribute("Spacing").as_string(), spacing))
    doc.fail("malformed Spacing");
  if (image.attribute("Direction") &&
      !parseNumbers(image.attribute("Direction").as_string(), direction))
    doc.fail("malformed Direction (9 numbers)");
  long long dims[3];
  for (int a = 0; a < 3; ++a) {
    dims[a] = static_cast<long long>(whole[2 * a + 1] - whole[2 * a]) + 1;
    if (dims[a] < 2) doc.fail("WholeExtent must span at least 2 points on every axis");
    if (!(spacing[a] > 0)) doc.fail("Spacing must be > 0");
  }
  const double count = double(dims[0]) * dims[1] * dims[2];
  checkGridSamples(count, desc.file, desc.path + ".file");
  // However encoded (zlib expands at most ~1032:1), the file must be able to hold the
  // samples: checked before the lattice is allocated.
  std::error_code ec;
  const double fileBytes = double(std::filesystem::file_size(desc.file, ec));
  if (count > 1100 * fileBytes + 4096)
    doc.fail("a file of " + std::to_string(std::uintmax_t(fileBytes)) + " bytes cannot hold " +
             std::to_string(std::uintmax_t(count)) + " samples");

  GridField field;
  field.samples = DenseSamples(int(dims[0]), int(dims[1]), int(dims[2]));
  float* out = field.samples.data();
  double covered = 0;
  for (pugi::xml_node piece : image.children("Piece")) {
    double extent[6];
    if (!parseNumbers(piece.attribute("Extent").as_string(), extent) || !integers(extent))
      doc.fail("Piece needs Extent (6 integers)");
    long long n[3], at[3];
    for (int a = 0; a < 3; ++a) {
      at[a] = static_cast<long long>(extent[2 * a] - whole[2 * a]);
      n[a] = static_cast<long long>(extent[2 * a + 1] - extent[2 * a]) + 1;
      if (at[a] < 0 || n[a] < 1 || at[a] + n[a] > dims[a])
        doc.fail("a Piece's Extent lies outside the WholeExtent");
    }
    const pugi::xml_node points = piece.child("PointData");
    const std::string wanted =
        !desc.array.empty() ? desc.array : points.attribute("Scalars").as_string();
    const pugi::xml_node array = vtk_xml::findArray(points, wanted);
    if (!array) {
      if (piece.child("CellData").child("DataArray") && !points.child("DataArray"))
        doc.fail("only cell data: fieldray renders VTK image data from point data");
      doc.fail(wanted.empty() ? "no point data array"
                              : "no point data array named \"" + wanted + "\"");
    }
    const auto values = doc.values(array, std::size_t(n[0] * n[1] * n[2]), false);
    std::size_t i = 0;
    for (long long z = 0; z < n[2]; ++z)
      for (long long y = 0; y < n[1]; ++y)
        for (long long x = 0; x < n[0]; ++x)
          out[((at[2] + z) * dims[1] + at[1] + y) * dims[0] + at[0] + x] = toSample(values[i++]);
    covered += double(n[0]) * n[1] * n[2];
  }
  if (covered < count) doc.fail("the pieces do not cover the WholeExtent");
  field.extentMax = Vec3d(double(dims[0] - 1), double(dims[1] - 1), double(dims[2] - 1));
  Mat3d d(direction[0], direction[1], direction[2], direction[3], direction[4], direction[5],
          direction[6], direction[7], direction[8]);
  const Mat3d scale(spacing[0], 0.0, 0.0, 0.0, spacing[1], 0.0, 0.0, 0.0, spacing[2]);
  field.worldFromIndex.linear = d * scale;
  field.worldFromIndex.offset = Vec3d(origin[0], origin[1], origin[2]) +
                                field.worldFromIndex.linear * Vec3d(whole[0], whole[2], whole[4]);
  if (std::abs(field.worldFromIndex.linear.det()) < 1e-300) doc.fail("Direction is singular");
  const pugi::xml_node points = image.child("Piece").child("PointData");
  field.info = fieldInfoFromName(
      vtk_xml::findArray(points,
                         !desc.array.empty() ? desc.array : points.attribute("Scalars").as_string())
          .attribute("Name")
          .as_string());
  normalizeGridSamples(field, desc);  // after the name: field.value auto reads it
  return field;
}

}  // namespace fieldray

namespace fieldray {

std::vector<VtkGridArray> listVtiFieldArrays(const FieldDesc& desc) {
  const vtk_xml::Document doc(desc.file, desc.path + ".file", "ImageData");
  std::vector<VtkGridArray> arrays;
  for (pugi::xml_node piece : doc.dataset().children("Piece")) {
    double extent[6];
    if (!parseNumbers(piece.attribute("Extent").as_string(), extent))
      doc.fail("Piece needs Extent (6 integers)");
    double tuples = 1;
    for (int a = 0; a < 3; ++a) tuples *= std::max(0.0, extent[2 * a + 1] - extent[2 * a] + 1);
    checkGridSamples(tuples, desc.file, desc.path + ".file");
    std::size_t k = 0;
    for (pugi::xml_node a : piece.child("PointData").children("DataArray")) {
      const auto values = doc.values(a, std::size_t(tuples), false);  // magnitudes
      if (values.empty()) continue;
      const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
      if (k >= arrays.size())
        arrays.push_back({a.attribute("Name").as_string(),
                          a.attribute("NumberOfComponents").as_int(1), *lo, *hi});
      arrays[k].lo = std::min(arrays[k].lo, *lo);
      arrays[k].hi = std::max(arrays[k].hi, *hi);
      ++k;
    }
  }
  return arrays;
}

}  // namespace fieldray
