// Legacy VTK STRUCTURED_POINTS (`.vtk`, ASCII or BINARY): the format is a few keyword lines
// and a payload, small enough to read by hand (VTK itself is not in the stack). Binary
// payloads are big-endian. The array is chosen by name (`field.array`, default the first
// SCALARS, VECTORS or NORMALS array of the POINT_DATA; a vector renders as its magnitude).
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "fieldray/io/tuple_magnitude.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "vtk_legacy_io.h"

namespace fieldray {
using vtk_legacy::decodeBigEndian;

namespace {

/// Reads the header and the POINT_DATA arrays (SCALARS of 1 to 4 components, VECTORS,
/// NORMALS: a tuple renders as its magnitude) up to the wanted one (field.array, default
/// the first); with `arrays` it reads every array to the end and lists them.
GridField readStructuredPoints(const FieldDesc& desc, std::vector<VtkGridArray>* arrays) {
  const std::string path = desc.path + ".file";
  std::ifstream in(desc.file, std::ios::binary);
  if (!in) throw InputError(desc.file, path, "cannot open file");
  const auto fileSize = std::filesystem::file_size(desc.file);
  auto fail = [&](const std::string& why) -> InputError {
    return InputError(desc.file, path, why);
  };
  std::string line;
  std::getline(in, line);
  if (line.rfind("# vtk DataFile", 0) != 0) throw fail("not a legacy VTK file");
  std::getline(in, line);  // title
  std::string encoding;
  in >> encoding;  // blank lines may precede it
  if (encoding != "ASCII" && encoding != "BINARY")
    throw fail("expected ASCII or BINARY, got \"" + encoding + "\"");
  const bool binary = encoding == "BINARY";

  long long dims[3] = {0, 0, 0};
  Vec3d spacing(1, 1, 1), origin(0, 0, 0);
  std::string word, dataset;
  long long points = -1;
  std::optional<GridField> found;
  while (in >> word) {
    if (word == "DATASET") {
      in >> dataset;
      if (dataset != "STRUCTURED_POINTS")
        throw fail("DATASET " + dataset + " is not STRUCTURED_POINTS");
    } else if (word == "DIMENSIONS") {
      in >> dims[0] >> dims[1] >> dims[2];
    } else if (word == "SPACING" || word == "ASPECT_RATIO") {
      in >> spacing[0] >> spacing[1] >> spacing[2];
    } else if (word == "ORIGIN") {
      in >> origin[0] >> origin[1] >> origin[2];
    } else if (word == "POINT_DATA") {
      in >> points;
    } else if (word == "SCALARS" || word == "VECTORS" || word == "NORMALS") {
      std::string name, type, rest;
      in >> name >> type;
      int components = 3;
      if (word == "SCALARS") {
        std::getline(in, rest);  // optional component count
        components = 1;
        std::istringstream(rest) >> components;
        if (components < 1 || components > 4)
          throw fail("SCALARS " + name + " has " + std::to_string(components) + " components");
        std::string lookup, table;
        in >> lookup >> table;
        if (lookup != "LOOKUP_TABLE") throw fail("expected LOOKUP_TABLE after SCALARS " + name);
      }
      in.get();  // the newline before the payload
      const std::string what = word + " " + name;
      if (!in) throw fail("file ended in the header");
      if (dataset.empty()) throw fail("no DATASET line before the data");
      if (points < 0) throw fail(word + " before POINT_DATA");
      for (long long d : dims)
        if (d < 2) throw fail("DIMENSIONS must be at least 2 on every axis");
      const double count = double(dims[0]) * dims[1] * dims[2];
      if (count != double(points))
        throw fail("POINT_DATA " + std::to_string(points) + " does not match DIMENSIONS");
      checkGridSamples(count, desc.file, desc.path + ".file");
      const std::size_t typeBytes = vtk_legacy::typeSize(type);
      if (typeBytes == 0) throw fail("unsupported " + word + " type \"" + type + "\"");
      const bool wanted = !found && (desc.array.empty() || desc.array == name);
      const double values = count * components, bytes = values * double(typeBytes);
      if (binary && double(fileSize) - double(in.tellg()) < bytes)
        throw fail(what + " needs " + std::to_string(std::uintmax_t(bytes)) +
                   " bytes, the file ends before");
      // ASCII values take at least two bytes each ("0 "): checked before allocating.
      if (!binary && double(fileSize) - double(in.tellg()) + 1 < 2 * values)
        throw fail(what + " needs " + std::to_string(std::uintmax_t(values)) +
                   " values, the file ends before");
      if (!wanted && !arrays) {
        // Skip this array's payload.
        if (binary) {
          in.seekg(std::streamoff(bytes), std::ios::cur);
        } else {
          double skip;
          for (double i = 0; i < values && (in >> skip); ++i) {
          }
        }
        continue;
      }
      std::vector<double> tuples(static_cast<std::size_t>(values));
      if (binary) {
        std::vector<unsigned char> payload(static_cast<std::size_t>(bytes));
        if (!in.read(reinterpret_cast<char*>(payload.data()), std::streamsize(payload.size())))
          throw fail("file ended in the data");
        for (std::size_t i = 0; i < tuples.size(); ++i)
          tuples[i] = decodeBigEndian(type, &payload[i * typeBytes]);
      } else {
        for (double& v : tuples)
          if (!(in >> v)) throw fail("file ended or holds a non-number in the data");
      }
      tuples = tupleMagnitudes(std::move(tuples), components);
      if (arrays) {
        const auto [lo, hi] = std::minmax_element(tuples.begin(), tuples.end());
        arrays->push_back({name, components, *lo, *hi});
      }
      if (!wanted) continue;
      GridField field;
      field.samples = DenseSamples(int(dims[0]), int(dims[1]), int(dims[2]));
      std::transform(tuples.begin(), tuples.end(), field.samples.data(), toSample);
      field.extentMax = Vec3d(dims[0] - 1, dims[1] - 1, dims[2] - 1);
      for (int a = 0; a < 3; ++a)
        if (!(spacing[a] > 0)) throw fail("SPACING must be > 0");
      field.worldFromIndex = Affine::scaleTranslate(spacing, origin);
      field.info = fieldInfoFromName(name);
      normalizeGridSamples(field, desc);  // after the name: field.value auto reads it
      if (!arrays) return field;
      found = std::move(field);
    } else if (word == "FIELD" || word == "TENSORS" || word == "CELL_DATA") {
      if (found) return std::move(*found);  // what follows is not read
      throw fail(
          "cannot read \"" + word + "\" sections; no point array " +
          (desc.array.empty() ? std::string("before it") : "\"" + desc.array + "\" before it"));
    }
  }
  if (found) return std::move(*found);
  throw fail(desc.array.empty() ? "no SCALARS or VECTORS array"
                                : "no point array named \"" + desc.array + "\"");
}

}  // namespace

GridField loadVtkField(const FieldDesc& desc) { return readStructuredPoints(desc, nullptr); }

std::vector<VtkGridArray> listVtkFieldArrays(const FieldDesc& desc) {
  std::vector<VtkGridArray> arrays;
  readStructuredPoints(desc, &arrays);
  return arrays;
}

}  // namespace fieldray
