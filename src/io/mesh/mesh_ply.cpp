// PLY meshes (ASCII and both binary byte orders) read by fieldray itself, not by assimp.
// Written by hand because assimp's PLY importer trusts the file: damaged binary PLYs that pass
// every header check still abort the process inside its post-processing (found by fuzzing),
// and no other Debian package reads PLY. The format is small (Bourke's 1994
// description): a text header of elements and their properties, then the elements in order.
// Every count and index is checked against the bytes that are left before it is used.
#include "fieldray/io/mesh/mesh_ply.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "fieldray/util/error.h"

namespace fieldray {

namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parseScalar(const std::string& name, Scalar& out) {
  static const std::pair<const char*, Scalar> names[] = {
      {"char", Scalar::Int8},      {"int8", Scalar::Int8},       {"uchar", Scalar::UInt8},
      {"uint8", Scalar::UInt8},    {"short", Scalar::Int16},     {"int16", Scalar::Int16},
      {"ushort", Scalar::UInt16},  {"uint16", Scalar::UInt16},   {"int", Scalar::Int32},
      {"int32", Scalar::Int32},    {"uint", Scalar::UInt32},     {"uint32", Scalar::UInt32},
      {"float", Scalar::Float32},  {"float32", Scalar::Float32}, {"double", Scalar::Float64},
      {"float64", Scalar::Float64}};
  for (const auto& [n, s] : names)
    if (name == n) {
      out = s;
      return true;
    }
  return false;
}

std::size_t scalarBytes(Scalar s) {
  switch (s) {
    case Scalar::Int8:
    case Scalar::UInt8:
      return 1;
    case Scalar::Int16:
    case Scalar::UInt16:
      return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32:
      return 4;
    case Scalar::Float64:
      return 8;
  }
  return 1;
}

/// A value read for an integer property, for a message: it may be far outside any integer type.
std::string integerText(double v) {
  if (std::abs(v) < 1e15) return std::to_string(std::int64_t(v));
  std::ostringstream text;
  text << v;
  return text.str();
}

bool isInteger(Scalar s) { return s != Scalar::Float32 && s != Scalar::Float64; }

struct Property {
  std::string name;
  bool list = false;
  Scalar count = Scalar::UInt8;  ///< the list's length type (lists only)
  Scalar item = Scalar::Float32;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

bool hostIsBigEndian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

enum class Encoding { Ascii, LittleEndian, BigEndian };

/// The body after the header: scalars read one at a time, every read bounds-checked.
class Body {
 public:
  Body(const std::string& bytes, std::size_t at, Encoding encoding, const std::string& file,
       const std::string& jsonPath)
      : bytes_(bytes), at_(at), encoding_(encoding), file_(file), jsonPath_(jsonPath) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(file_, jsonPath_, "not a valid PLY file: " + what);
  }
  std::size_t left() const { return bytes_.size() - at_; }

  double read(Scalar s, const char* what) {
    return encoding_ == Encoding::Ascii ? readText(s, what) : readBinary(s, what);
  }

 private:
  double readBinary(Scalar s, const char* what) {
    const std::size_t n = scalarBytes(s);
    if (n > left()) fail(std::string("the file ends inside ") + what + " (truncated?)");
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + at_, n);
    at_ += n;
    const bool swap = (encoding_ == Encoding::BigEndian) != hostIsBigEndian();
    if (swap) std::reverse(raw, raw + n);
    auto as = [&](auto value) {
      std::memcpy(&value, raw, sizeof value);
      return double(value);
    };
    switch (s) {
      case Scalar::Int8:
        return as(std::int8_t());
      case Scalar::UInt8:
        return as(std::uint8_t());
      case Scalar::Int16:
        return as(std::int16_t());
      case Scalar::UInt16:
        return as(std::uint16_t());
      case Scalar::Int32:
        return as(std::int32_t());
      case Scalar::UInt32:
        return as(std::uint32_t());
      case Scalar::Float32:
        return as(float());
      case Scalar::Float64:
        return as(double());
    }
    return 0;
  }

  double readText(Scalar s, const char* what) {
    const char* p = bytes_.data() + at_;
    const char* end = bytes_.data() + bytes_.size();
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p == end) fail(std::string("the file ends before ") + what + " (truncated?)");
    double value = 0;
    const auto r = std::from_chars(p, end, value);
    if (r.ec != std::errc() || (r.ptr < end && !std::isspace(static_cast<unsigned char>(*r.ptr))) ||
        (isInteger(s) && !(std::isfinite(value) && value == std::floor(value))))
      fail(std::string(what) + " is not a number at byte " + std::to_string(p - bytes_.data()));
    at_ = std::size_t(r.ptr - bytes_.data());
    return value;
  }

  const std::string& bytes_;
  std::size_t at_;
  Encoding encoding_;
  const std::string& file_;
  const std::string& jsonPath_;
};

}  // namespace

bool isPlyFile(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  char magic[4] = {};
  in.read(magic, 4);
  return in.gcount() == 4 && std::memcmp(magic, "ply", 3) == 0 &&
         (magic[3] == '\n' || magic[3] == '\r');
}

TriangleMesh loadPlyMesh(const std::string& file, const std::string& jsonPath) {
  auto fail = [&](const std::string& what) -> void {
    throw InputError(file, jsonPath, "not a valid PLY file: " + what);
  };
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) throw InputError(file, jsonPath, "cannot read mesh file");

  // The header: lines up to "end_header", which ends with '\n' (a "\r\n" file's too).
  Encoding encoding = Encoding::Ascii;
  bool formatSeen = false;
  std::vector<Element> elements;
  std::size_t at = 0, bodyAt = 0;
  for (int line = 0; bodyAt == 0; ++line) {
    const std::size_t eol = bytes.find('\n', at);
    if (eol == std::string::npos || line > 100000) fail("the header has no end_header line");
    std::string text = bytes.substr(at, eol - at);
    if (!text.empty() && text.back() == '\r') text.pop_back();
    at = eol + 1;
    std::istringstream words(text);
    std::string word;
    words >> word;
    const std::string where = " (header line " + std::to_string(line + 1) + ")";
    if (line == 0) {
      if (text != "ply") fail("the first line is not \"ply\"");
    } else if (word == "format") {
      std::string name, version;
      words >> name >> version;
      if (name == "ascii")
        encoding = Encoding::Ascii;
      else if (name == "binary_little_endian")
        encoding = Encoding::LittleEndian;
      else if (name == "binary_big_endian")
        encoding = Encoding::BigEndian;
      else
        fail("unknown format \"" + name + "\"" + where);
      if (version != "1.0") fail("format version \"" + version + "\" is not 1.0" + where);
      formatSeen = true;
    } else if (word == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      const auto r = std::from_chars(count.data(), count.data() + count.size(), e.count);
      if (e.name.empty() || r.ec != std::errc() || r.ptr != count.data() + count.size())
        fail("an element needs a name and a count" + where);
      elements.push_back(std::move(e));
    } else if (word == "property") {
      if (elements.empty()) fail("a property before any element" + where);
      Property p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string countType, itemType;
        words >> countType >> itemType >> p.name;
        p.list = true;
        if (!parseScalar(countType, p.count) || !isInteger(p.count) ||
            !parseScalar(itemType, p.item))
          fail("unknown list types \"" + countType + " " + itemType + "\"" + where);
      } else {
        words >> p.name;
        if (!parseScalar(type, p.item)) fail("unknown property type \"" + type + "\"" + where);
      }
      if (p.name.empty()) fail("a property without a name" + where);
      elements.back().properties.push_back(std::move(p));
    } else if (word == "end_header") {
      bodyAt = at;
    } else if (word != "comment" && word != "obj_info" && !word.empty()) {
      fail("unknown header line \"" + word + "\"" + where);
    }
  }
  if (!formatSeen) fail("the header has no format line");

  Body body(bytes, bodyAt, encoding, file, jsonPath);
  TriangleMesh mesh;
  bool sawVertices = false;
  for (const Element& e : elements) {
    // Each element takes at least one byte per scalar it holds (binary), or two ("0 ").
    std::size_t minimum = 0;
    for (const Property& p : e.properties)
      minimum += p.list ? scalarBytes(p.count) : scalarBytes(p.item);
    if (encoding == Encoding::Ascii) minimum = 2 * e.properties.size();
    if (minimum && e.count > body.left() / minimum)
      fail("element \"" + e.name + "\" claims " + std::to_string(e.count) +
           " items, more than the file's remaining " + std::to_string(body.left()) + " bytes hold");
    const bool isVertex = e.name == "vertex", isFace = e.name == "face";
    int axis[3] = {-1, -1, -1};
    int indices = -1;
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (isVertex && !p.list && p.name.size() == 1 && p.name[0] >= 'x' && p.name[0] <= 'z')
        axis[p.name[0] - 'x'] = int(i);
      if (isFace && p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        if (!isInteger(p.item)) fail("face indices of a floating-point type");
        indices = int(i);
      }
    }
    if (isVertex) {
      if (sawVertices) fail("two vertex elements");
      if (axis[0] < 0 || axis[1] < 0 || axis[2] < 0) fail("vertices without x, y and z");
      sawVertices = true;
      mesh.vertices.reserve(e.count);
    }
    // An element without properties holds no bytes, whatever its count (found by fuzzing:
    // 1.6e13 empty items took hours to "read").
    if (e.properties.empty()) continue;
    std::vector<double> polygon;
    for (std::uint64_t item = 0; item < e.count; ++item) {
      Vec3d position(0, 0, 0);
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const Property& p = e.properties[i];
        if (!p.list) {
          const double v = body.read(p.item, "a property value");
          for (int a = 0; a < 3; ++a)
            if (axis[a] == int(i)) position[a] = v;
          continue;
        }
        const double n = body.read(p.count, "a list length");
        if (n < 0 ||
            n > double(body.left()) / (encoding == Encoding::Ascii ? 2 : scalarBytes(p.item)))
          fail("a list of " + integerText(n) + " items in element \"" + e.name + "\" " +
               std::to_string(item) + " runs past the file's end");
        polygon.resize(std::size_t(n));
        for (double& v : polygon) v = body.read(p.item, "a list item");
        if (int(i) != indices) continue;
        for (double v : polygon)
          if (v < 0 || v > double(std::numeric_limits<std::uint32_t>::max()))
            fail("face " + std::to_string(item) + " refers to vertex " + integerText(v));
        // A fan: exact for the triangles and convex polygons PLY files hold in practice.
        for (std::size_t k = 2; k < polygon.size(); ++k)
          mesh.triangles.push_back({std::uint32_t(polygon[0]), std::uint32_t(polygon[k - 1]),
                                    std::uint32_t(polygon[k])});
      }
      if (isVertex) mesh.vertices.push_back(position);
    }
  }
  if (!sawVertices) fail("no vertex element");
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t v : mesh.triangles[t])
      if (v >= mesh.vertices.size())
        fail("a face refers to vertex " + std::to_string(v) + " of " +
             std::to_string(mesh.vertices.size()));
  return mesh;
}

}  // namespace fieldray
