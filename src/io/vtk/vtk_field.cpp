// Legacy VTK STRUCTURED_POINTS (`.vtk`, ASCII or BINARY): the format is a few keyword lines
// and a payload, small enough to read by hand (VTK itself is not in the stack). Binary
// payloads are big-endian. The array is chosen by name (`field.array`, default the first
// SCALARS array of the POINT_DATA).
#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "vtk_legacy_io.h"

namespace fieldray {
using vtk_legacy::decodeBigEndian;

GridField loadVtkField(const FieldDesc& desc) {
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
    } else if (word == "SCALARS") {
      std::string name, type, rest;
      in >> name >> type;
      std::getline(in, rest);  // optional component count
      int components = 1;
      std::istringstream(rest) >> components;
      if (components != 1)
        throw fail("SCALARS " + name + " has " + std::to_string(components) + " components");
      std::string lookup, table;
      in >> lookup >> table;
      if (lookup != "LOOKUP_TABLE") throw fail("expected LOOKUP_TABLE after SCALARS " + name);
      in.get();  // the newline before the payload
      if (!in) throw fail("file ended in the header");
      if (dataset.empty()) throw fail("no DATASET line before the data");
      if (points < 0) throw fail("SCALARS before POINT_DATA");
      for (long long d : dims)
        if (d < 2) throw fail("DIMENSIONS must be at least 2 on every axis");
      const double count = double(dims[0]) * dims[1] * dims[2];
      if (count != double(points))
        throw fail("POINT_DATA " + std::to_string(points) + " does not match DIMENSIONS");
      checkGridSamples(count, desc.file, desc.path + ".file");
      const std::size_t typeBytes = vtk_legacy::typeSize(type);
      if (typeBytes == 0) throw fail("unsupported SCALARS type \"" + type + "\"");
      const bool wanted = desc.array.empty() || desc.array == name;
      const double bytes = count * double(typeBytes);
      if (binary && double(fileSize) - double(in.tellg()) < bytes)
        throw fail("SCALARS " + name + " needs " + std::to_string(std::uintmax_t(bytes)) +
                   " bytes, the file ends before");
      // ASCII values take at least two bytes each ("0 "): checked before allocating.
      if (!binary && double(fileSize) - double(in.tellg()) + 1 < 2 * count)
        throw fail("SCALARS " + name + " needs " + std::to_string(std::uintmax_t(count)) +
                   " values, the file ends before");
      if (!wanted) {
        // Skip this array's payload.
        if (binary) {
          in.seekg(std::streamoff(bytes), std::ios::cur);
        } else {
          double skip;
          for (double i = 0; i < count && (in >> skip); ++i) {
          }
        }
        continue;
      }
      GridField field;
      field.samples = DenseSamples(int(dims[0]), int(dims[1]), int(dims[2]));
      float* out = field.samples.data();
      const std::size_t n = field.samples.size();
      if (binary) {
        std::vector<unsigned char> payload(static_cast<std::size_t>(bytes));
        if (!in.read(reinterpret_cast<char*>(payload.data()), std::streamsize(payload.size())))
          throw fail("file ended in the data");
        for (std::size_t i = 0; i < n; ++i)
          out[i] = float(decodeBigEndian(type, &payload[i * typeBytes]));
      } else {
        for (std::size_t i = 0; i < n; ++i) {
          double v;
          if (!(in >> v)) throw fail("file ended or holds a non-number in the data");
          out[i] = float(v);
        }
      }
      normalizeGridSamples(field, desc);
      field.extentMax = Vec3d(dims[0] - 1, dims[1] - 1, dims[2] - 1);
      for (int a = 0; a < 3; ++a)
        if (!(spacing[a] > 0)) throw fail("SPACING must be > 0");
      field.worldFromIndex = Affine::scaleTranslate(spacing, origin);
      return field;
    } else if (word == "FIELD" || word == "VECTORS" || word == "NORMALS" || word == "CELL_DATA") {
      throw fail(
          "cannot read \"" + word + "\" sections; no SCALARS array " +
          (desc.array.empty() ? std::string("before it") : "\"" + desc.array + "\" before it"));
    }
  }
  throw fail(desc.array.empty() ? "no SCALARS array"
                                : "no SCALARS array named \"" + desc.array + "\"");
}

}  // namespace fieldray
