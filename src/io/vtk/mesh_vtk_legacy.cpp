// Legacy VTK UNSTRUCTURED_GRID (`.vtk`, ASCII or BINARY, big-endian): POINTS, CELLS in both
// the classic layout (count, ids… per cell) and VTK 5.1's OFFSETS/CONNECTIVITY, CELL_TYPES,
// and POINT_DATA/CELL_DATA arrays given as SCALARS or FIELD arrays. The other attributes
// (VECTORS, NORMALS, TENSORS, …) are skipped. Every count is checked against the bytes left
// in the file before anything is allocated.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "fieldray/field/tet_mesh.h"
#include "fieldray/io/mesh/tet_mesh_files.h"
#include "fieldray/io/tuple_magnitude.h"
#include "fieldray/util/error.h"
#include "vtk_legacy_io.h"

namespace fieldray {
namespace {

class LegacyReader {
 public:
  LegacyReader(const std::string& file, const std::string& jsonPath)
      : file_(file), path_(jsonPath), in_(file, std::ios::binary) {
    if (!in_) throw fail("cannot open file");
    size_ = std::filesystem::file_size(file);
  }

  InputError fail(const std::string& why) const { return InputError(file_, path_, why); }

  /// An entry of an integer list as an index, or the error that names the list.
  std::int64_t integer(double v, const char* list) const {
    if (!fitsCellIndex(v)) throw fail(std::string(list) + " holds " + std::to_string(v));
    return std::int64_t(v);
  }

  UnstructuredCells read() {
    std::string line;
    std::getline(in_, line);
    if (line.rfind("# vtk DataFile", 0) != 0) throw fail("not a legacy VTK file");
    std::getline(in_, line);  // title
    std::string encoding;
    in_ >> encoding;
    if (encoding != "ASCII" && encoding != "BINARY")
      throw fail("expected ASCII or BINARY, got \"" + encoding + "\"");
    binary_ = encoding == "BINARY";

    UnstructuredCells cells;
    std::string word, dataset;
    bool havePoints = false, haveCells = false, haveTypes = false;
    bool attrPerCell = false;
    long long attrCount = -1;
    std::vector<double> cellList;  // classic CELLS payload
    std::string previous;
    while (in_ >> word) {
      const std::string section = previous;
      previous = word;
      if (word == "DATASET") {
        in_ >> dataset;
        if (dataset != "UNSTRUCTURED_GRID")
          throw fail("DATASET " + dataset + " is not UNSTRUCTURED_GRID");
      } else if (word == "POINTS") {
        const long long n = count("POINTS");
        const std::string type = token("POINTS");
        const auto xyz = values(3 * n, type, "POINTS");
        cells.points.resize(n);
        for (long long i = 0; i < n; ++i)
          cells.points[i] = Vec3d(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
        havePoints = true;
      } else if (word == "CELLS") {
        const long long a = count("CELLS"), b = count("CELLS");
        std::streampos here = in_.tellg();
        std::string next;
        in_ >> next;
        if (next == "OFFSETS") {
          // VTK 5.1: a = number of offsets (cells + 1), b = connectivity length.
          const auto offsets = values(a, token("OFFSETS"), "OFFSETS");
          std::string conn;
          in_ >> conn;
          if (conn != "CONNECTIVITY") throw fail("expected CONNECTIVITY after OFFSETS");
          const auto ids = values(b, token("CONNECTIVITY"), "CONNECTIVITY");
          for (double v : offsets) cells.offsets.push_back(integer(v, "OFFSETS"));
          for (double v : ids) cells.connectivity.push_back(integer(v, "CONNECTIVITY"));
        } else {
          in_.clear();
          in_.seekg(here);
          cellList = values(b, "int", "CELLS");
          cells.offsets.clear();
          cells.connectivity.clear();
          std::size_t i = 0;
          for (long long c = 0; c < a; ++c) {
            if (i >= cellList.size())
              throw fail("CELLS lists fewer cells than its count " + std::to_string(a));
            const std::int64_t k = integer(cellList[i++], "CELLS");
            if (k < 0 || i + std::size_t(k) > cellList.size())
              throw fail("CELLS entry " + std::to_string(c) + " runs past the list");
            cells.offsets.push_back(std::int64_t(cells.connectivity.size()));
            for (long long j = 0; j < k; ++j)
              cells.connectivity.push_back(integer(cellList[i++], "CELLS"));
          }
          if (i != cellList.size())
            throw fail("CELLS size " + std::to_string(b) + " does not match its cells");
          cells.offsets.push_back(std::int64_t(cells.connectivity.size()));
        }
        haveCells = true;
      } else if (word == "CELL_TYPES") {
        const long long n = count("CELL_TYPES");
        const auto t = values(n, "int", "CELL_TYPES");
        for (double type : t)  // a double outside 0…255 has no uint8 value
          if (!(type >= 0 && type <= 255 && type == std::floor(type)))
            throw fail("CELL_TYPES holds " + std::to_string(type) + " (VTK types are 0 … 255)");
        cells.types.assign(t.begin(), t.end());
        haveTypes = true;
      } else if (word == "POINT_DATA" || word == "CELL_DATA") {
        attrPerCell = word == "CELL_DATA";
        attrCount = count(word);
      } else if (word == "SCALARS") {
        if (attrCount < 0) throw fail("SCALARS before POINT_DATA or CELL_DATA");
        const std::string name = token("SCALARS"), type = token("SCALARS");
        std::string rest;
        std::getline(in_, rest);
        int components = 1;
        std::istringstream(rest) >> components;
        if (components < 1 || components > 4)
          throw fail("SCALARS " + name + " has " + std::to_string(components) + " components");
        if (token("SCALARS") != "LOOKUP_TABLE")
          throw fail("expected LOOKUP_TABLE after SCALARS " + name);
        token("LOOKUP_TABLE");
        addArray(cells, name, attrPerCell, values(attrCount * components, type, "SCALARS " + name),
                 components);
      } else if (word == "FIELD") {
        token("FIELD");
        const long long arrays = count("FIELD");
        for (long long a = 0; a < arrays; ++a) {
          const std::string name = token("FIELD");
          const long long components = count("FIELD " + name), tuples = count("FIELD " + name);
          const std::string type = token("FIELD " + name);
          auto v = values(components * tuples, type, "FIELD array " + name);
          // Dataset-level field data (before POINT_DATA/CELL_DATA) is metadata, not a field.
          if (attrCount >= 0 && tuples == attrCount)
            addArray(cells, name, attrPerCell, std::move(v), int(components));
        }
      } else if (word == "VECTORS" || word == "NORMALS") {
        if (attrCount < 0) throw fail(word + " before POINT_DATA or CELL_DATA");
        const std::string name = token(word), type = token(word);
        addArray(cells, name, attrPerCell, values(3 * attrCount, type, word + " " + name), 3);
      } else if (word == "TENSORS") {
        const std::string name = token(word), type = token(word);
        values(9 * std::max(attrCount, 0LL), type, word + " " + name);
      } else if (word == "TEXTURE_COORDINATES") {
        const std::string name = token(word);
        const long long dim = count(word);
        values(dim * std::max(attrCount, 0LL), token(word), word + " " + name);
      } else if (word == "LOOKUP_TABLE") {
        token(word);
        values(4 * count(word), binary_ ? "unsigned_char" : "float", "LOOKUP_TABLE");
      } else if (word == "METADATA") {
        // VTK 9's information block: lines up to the next blank line.
        std::getline(in_, line);
        while (std::getline(in_, line) && !line.empty()) {
        }
      } else {
        throw fail("unexpected \"" + word + "\"" +
                   (section.empty() ? "" : " after " + section + " (more values than its count?)"));
      }
    }
    if (dataset.empty()) throw fail("no DATASET line");
    if (!havePoints) throw fail("no POINTS");
    if (!haveCells) throw fail("no CELLS");
    if (!haveTypes) throw fail("no CELL_TYPES");
    if (cells.offsets.size() != cells.types.size() + 1)
      throw fail("CELLS has " + std::to_string(cells.offsets.size() - 1) + " cells, CELL_TYPES " +
                 std::to_string(cells.types.size()));
    return cells;
  }

 private:
  std::string token(const std::string& where) {
    std::string t;
    if (!(in_ >> t)) throw fail("file ended in " + where);
    return t;
  }
  long long count(const std::string& where) {
    const std::string t = token(where);
    long long n;
    std::size_t used = 0;
    try {
      n = std::stoll(t, &used);
    } catch (const std::exception&) {
      throw fail("expected a count in " + where + ", got \"" + t + "\"");
    }
    if (used != t.size() || n < 0)
      throw fail("expected a count in " + where + ", got \"" + t + "\"");
    // Every counted item takes at least a byte of the file: larger counts are lies, and
    // refusing them keeps the products below (3·n, …) from overflowing.
    if (double(n) > double(size_))
      throw fail(where + " count " + t + " exceeds the file's " + std::to_string(size_) + " bytes");
    return n;
  }

  /// n values of `type` (binary: big-endian, after the rest of the keyword line).
  std::vector<double> values(long long n, const std::string& type, const std::string& where) {
    const std::size_t bytes = vtk_legacy::typeSize(type);
    if (bytes == 0) throw fail("unsupported type \"" + type + "\" in " + where);
    const double left = double(size_) - double(in_.tellg());
    // ASCII values take at least two bytes each ("0 ").
    if (double(n) * (binary_ ? double(bytes) : 2.0) > left + 1)
      throw fail(where + " needs " + std::to_string(n) + " values, the file ends before");
    std::vector<double> out(static_cast<std::size_t>(n));
    if (binary_) {
      in_.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
      std::vector<unsigned char> raw(out.size() * bytes);
      if (!in_.read(reinterpret_cast<char*>(raw.data()), std::streamsize(raw.size())))
        throw fail("file ended in " + where);
      for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = vtk_legacy::decodeBigEndian(type, &raw[i * bytes]);
    } else {
      for (double& v : out)
        if (!(in_ >> v)) throw fail("file ended or holds a non-number in " + where);
    }
    return out;
  }

  static void addArray(UnstructuredCells& cells, const std::string& name, bool perCell,
                       std::vector<double> v, int components) {
    UnstructuredCells::Array a;
    a.name = name;
    a.perCell = perCell;
    a.components = components;
    a.values = tupleMagnitudes(std::move(v), components);
    cells.arrays.push_back(std::move(a));
  }

  std::string file_, path_;
  std::ifstream in_;
  std::uintmax_t size_ = 0;
  bool binary_ = false;
};

}  // namespace

UnstructuredCells readVtkUnstructured(const std::string& file, const std::string& jsonPath) {
  return LegacyReader(file, jsonPath).read();
}

bool isVtkUnstructured(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  for (int i = 0; i < 8 && std::getline(in, line); ++i)
    if (line.rfind("DATASET", 0) == 0) return line.find("UNSTRUCTURED_GRID") != std::string::npos;
  return false;
}

}  // namespace fieldray
