// Gmsh meshes (`.msh`, ASCII, versions 2.2 and 4.1): $Nodes, $Elements and the scalar
// $NodeData / $ElementData / $ElementNodeData blocks (the last block of a name wins: the
// latest time step).
// Node and element tags are arbitrary numbers in Gmsh; they are mapped to indices. Element
// types are mapped onto VTK's numbers (corner nodes first in both), so tet_mesh.cpp handles
// every file format alike.
#include <cmath>
#include <fstream>
#include <map>
#include <unordered_map>

#include "fieldray/field/tet_mesh.h"
#include "fieldray/io/mesh/tet_mesh_files.h"
#include "fieldray/io/tuple_magnitude.h"
#include "fieldray/util/error.h"

namespace fieldray {
namespace {

/// Gmsh element type → (VTK type, node count); VTK type 0 = skipped (no volume), -1 unknown.
std::pair<int, int> gmshType(int t) {
  switch (t) {
    case 4:
      return {10, 4};  // tet
    case 11:
      return {24, 10};  // quadratic tet
    case 29:
      return {24, 20};  // cubic tet: corners
    case 5:
      return {12, 8};  // hex
    case 12:
      return {29, 27};  // triquadratic hex
    case 17:
      return {25, 20};  // serendipity hex
    case 6:
      return {13, 6};  // prism
    case 13:
      return {32, 18};
    case 18:
      return {26, 15};
    case 7:
      return {14, 5};  // pyramid
    case 14:
      return {27, 14};
    case 19:
      return {27, 13};
    case 15:
      return {0, 1};  // point
    case 1:
      return {0, 2};  // lines, triangles, quads and their higher orders
    case 8:
      return {0, 3};
    case 2:
      return {0, 3};
    case 9:
      return {0, 6};
    case 3:
      return {0, 4};
    case 10:
      return {0, 9};
    case 16:
      return {0, 8};
    case 20:
      return {0, 9};
    case 21:
      return {0, 10};
    case 26:
      return {0, 4};
    default:
      return {-1, 0};
  }
}

class GmshReader {
 public:
  GmshReader(const std::string& file, const std::string& jsonPath)
      : file_(file), path_(jsonPath), in_(file) {
    if (!in_) throw fail("cannot open file");
  }

  InputError fail(const std::string& why) const { return InputError(file_, path_, why); }

  UnstructuredCells read() {
    UnstructuredCells cells;
    cells.offsets.push_back(0);
    std::map<std::string, UnstructuredCells::Array> data;  // by name; the last block wins
    std::string section;
    bool haveFormat = false, haveNodes = false, haveElements = false;
    while (in_ >> section) {
      if (section == "$MeshFormat") {
        in_ >> version_;
        int binary = 0, dataSize = 0;
        in_ >> binary >> dataSize;
        if (!in_) throw fail("malformed $MeshFormat");
        if (binary) throw fail("binary .msh files are not supported; save the mesh as ASCII");
        if (version_ != 2.2 && !(version_ >= 4.0 && version_ < 5))
          throw fail("unsupported .msh version " + std::to_string(version_));
        if (version_ >= 4.0 && version_ != 4.1)
          throw fail("unsupported .msh version " + std::to_string(version_) + " (use 2.2 or 4.1)");
        haveFormat = true;
        expect("$EndMeshFormat");
      } else if (section == "$Nodes") {
        if (!haveFormat) throw fail("$Nodes before $MeshFormat");
        version_ == 2.2 ? nodes22(cells) : nodes41(cells);
        haveNodes = true;
        expect("$EndNodes");
      } else if (section == "$Elements") {
        if (!haveNodes) throw fail("$Elements before $Nodes");
        version_ == 2.2 ? elements22(cells) : elements41(cells);
        haveElements = true;
        expect("$EndElements");
      } else if (section == "$NodeData" || section == "$ElementData" ||
                 section == "$ElementNodeData") {
        if (!haveElements) throw fail(section + " before $Elements");
        const DataKind kind = section == "$NodeData"      ? DataKind::Node
                              : section == "$ElementData" ? DataKind::Element
                                                          : DataKind::ElementNode;
        auto array = dataBlock(kind, cells);
        data[array.name] = std::move(array);
        expect("$End" + section.substr(1));
      } else if (section.size() > 1 && section[0] == '$') {
        // $PhysicalNames, $Entities, $PartitionedEntities, …: not needed.
        const std::string end = "$End" + section.substr(1);
        std::string w;
        while (in_ >> w && w != end) {
        }
        if (w != end) throw fail("file ended in " + section);
      } else {
        throw fail("unexpected \"" + section + "\" outside a section");
      }
    }
    if (!haveElements) throw fail("no $Elements section");
    for (auto& [name, a] : data) cells.arrays.push_back(std::move(a));
    return cells;
  }

 private:
  long long count(const char* what) {
    long long n;
    if (!(in_ >> n) || n < 0) throw fail(std::string("expected a count in ") + what);
    return n;
  }
  long long number(const char* what) {
    long long n;
    if (!(in_ >> n)) throw fail(std::string("file ended or holds a non-number in ") + what);
    return n;
  }
  double real(const char* what) {
    double v;
    if (!(in_ >> v)) throw fail(std::string("file ended or holds a non-number in ") + what);
    return v;
  }
  void expect(const std::string& word) {
    std::string w;
    if (!(in_ >> w) || w != word)
      throw fail("expected " + word + (w.empty() ? "" : ", got \"" + w + "\""));
  }
  /// A count that the rest of the file could hold (each item takes at least `bytes` characters).
  void plausible(long long n, int bytes, const char* what) {
    const auto here = in_.tellg();
    in_.seekg(0, std::ios::end);
    const auto left = in_.tellg() - here;
    in_.seekg(here);
    if (double(n) * bytes > double(left))
      throw fail(std::string(what) + " count " + std::to_string(n) + " exceeds the file");
  }

  void addNode(UnstructuredCells& cells, long long tag, const Vec3d& p) {
    if (!nodeIndex_.emplace(tag, std::int64_t(cells.points.size())).second)
      throw fail("node " + std::to_string(tag) + " defined twice");
    cells.points.push_back(p);
  }

  void nodes22(UnstructuredCells& cells) {
    const long long n = count("$Nodes");
    plausible(n, 8, "$Nodes");
    for (long long i = 0; i < n; ++i) {
      const long long tag = number("$Nodes");
      const double x = real("$Nodes"), y = real("$Nodes"), z = real("$Nodes");
      addNode(cells, tag, Vec3d(x, y, z));
    }
  }

  void nodes41(UnstructuredCells& cells) {
    const long long blocks = count("$Nodes"), n = count("$Nodes");
    number("$Nodes");
    number("$Nodes");  // min and max tag
    plausible(n, 8, "$Nodes");
    for (long long b = 0; b < blocks; ++b) {
      const long long dim = number("$Nodes");
      number("$Nodes");  // entity tag
      const long long parametric = number("$Nodes"), inBlock = count("$Nodes");
      plausible(inBlock, 8, "$Nodes block");
      std::vector<long long> tags(inBlock);
      for (auto& t : tags) t = number("$Nodes");
      for (long long i = 0; i < inBlock; ++i) {
        const double x = real("$Nodes"), y = real("$Nodes"), z = real("$Nodes");
        // Nodes on curves and surfaces may carry `dim` parametric coordinates.
        for (long long k = 0; parametric && k < dim; ++k) real("$Nodes");
        addNode(cells, tags[i], Vec3d(x, y, z));
      }
    }
    if (std::size_t(n) != cells.points.size())
      throw fail("$Nodes declares " + std::to_string(n) + " nodes, its blocks hold " +
                 std::to_string(cells.points.size()));
  }

  void addElement(UnstructuredCells& cells, long long tag, int gmsh,
                  const std::vector<long long>& nodeTags) {
    const auto [vtk, nodes] = gmshType(gmsh);
    if (vtk < 0)
      throw fail("element " + std::to_string(tag) + " has unsupported Gmsh type " +
                 std::to_string(gmsh));
    if (!elementIndex_.emplace(tag, std::int64_t(cells.types.size())).second)
      throw fail("element " + std::to_string(tag) + " defined twice");
    for (long long t : nodeTags) {
      const auto it = nodeIndex_.find(t);
      if (it == nodeIndex_.end())
        throw fail("element " + std::to_string(tag) + " uses undefined node " + std::to_string(t));
      cells.connectivity.push_back(it->second);
    }
    cells.offsets.push_back(std::int64_t(cells.connectivity.size()));
    cells.types.push_back(std::uint8_t(vtk == 0 ? 1 : vtk));  // 1 = VTK vertex: skipped
  }

  void elements22(UnstructuredCells& cells) {
    const long long n = count("$Elements");
    plausible(n, 8, "$Elements");
    std::vector<long long> nodes;
    for (long long i = 0; i < n; ++i) {
      const long long tag = number("$Elements");
      const int type = int(number("$Elements"));
      const long long tags = count("$Elements");
      for (long long k = 0; k < tags; ++k) number("$Elements");
      const int nodeCount = gmshType(type).second;
      if (nodeCount == 0)
        throw fail("element " + std::to_string(tag) + " has unsupported Gmsh type " +
                   std::to_string(type));
      nodes.resize(nodeCount);
      for (auto& t : nodes) t = number("$Elements");
      addElement(cells, tag, type, nodes);
    }
  }

  void elements41(UnstructuredCells& cells) {
    const long long blocks = count("$Elements"), n = count("$Elements");
    number("$Elements");
    number("$Elements");
    plausible(n, 8, "$Elements");
    std::vector<long long> nodes;
    for (long long b = 0; b < blocks; ++b) {
      number("$Elements");
      number("$Elements");
      const int type = int(number("$Elements"));
      const long long inBlock = count("$Elements");
      plausible(inBlock, 8, "$Elements block");
      const int nodeCount = gmshType(type).second;
      if (nodeCount == 0)
        throw fail("element block " + std::to_string(b) + " has unsupported Gmsh type " +
                   std::to_string(type));
      nodes.resize(nodeCount);
      for (long long i = 0; i < inBlock; ++i) {
        const long long tag = number("$Elements");
        for (auto& t : nodes) t = number("$Elements");
        addElement(cells, tag, type, nodes);
      }
    }
    if (std::size_t(n) != cells.types.size())
      throw fail("$Elements declares " + std::to_string(n) + " elements, its blocks hold " +
                 std::to_string(cells.types.size()));
  }

  enum class DataKind { Node, Element, ElementNode };

  /// $NodeData, $ElementData and $ElementNodeData (same layout in 2.2 and 4.1): string, real
  /// and integer tags, then one entry per node or element — "tag value…", or for element-node
  /// data "tag nodeCount value…" with one value per node of the element. The first component
  /// is kept. Element-node data (what Gmsh's own views often hold) is averaged onto the nodes,
  /// like cell data; nodes without a value read as NaN, which only matters (an error) if a tet
  /// uses them.
  UnstructuredCells::Array dataBlock(DataKind kind, const UnstructuredCells& cells) {
    const char* what = kind == DataKind::Node      ? "$NodeData"
                       : kind == DataKind::Element ? "$ElementData"
                                                   : "$ElementNodeData";
    UnstructuredCells::Array a;
    a.perCell = kind == DataKind::Element;
    const long long strings = count(what);
    std::string line;
    std::getline(in_, line);
    for (long long i = 0; i < strings; ++i) {
      if (!std::getline(in_, line)) throw fail(std::string("file ended in ") + what);
      if (i == 0) {
        const auto q0 = line.find('"'), q1 = line.rfind('"');
        a.name = q0 != std::string::npos && q1 > q0 ? line.substr(q0 + 1, q1 - q0 - 1) : line;
      }
    }
    const long long reals = count(what);
    for (long long i = 0; i < reals; ++i) real(what);
    const long long ints = count(what);
    if (ints < 3) throw fail(std::string(what) + " needs 3 integer tags (step, components, count)");
    number(what);
    const long long components = number(what), n = number(what);
    for (long long i = 3; i < ints; ++i) number(what);
    if (components < 1 || components > 9)
      throw fail(std::string(what) + " has " + std::to_string(components) + " components");
    a.components = int(components);
    const std::size_t size = kind == DataKind::Node ? cells.points.size() : cells.types.size();
    if (n < 0 || std::size_t(n) > size)
      throw fail(std::string(what) + " has " + std::to_string(n) + " entries for " +
                 std::to_string(size));
    const auto& index = kind == DataKind::Node ? nodeIndex_ : elementIndex_;
    const std::size_t out = kind == DataKind::Element ? cells.types.size() : cells.points.size();
    std::vector<double> sum(out, 0);
    std::vector<int> uses(out, 0);
    for (long long i = 0; i < n; ++i) {
      const long long tag = number(what);
      const auto it = index.find(tag);
      if (it == index.end())
        throw fail(std::string(what) + " \"" + a.name + "\" names unknown tag " +
                   std::to_string(tag));
      // A tuple's magnitude (tuple_magnitude.h), summed over an element's nodes.
      const auto magnitude = [&] {
        std::vector<double> tuple(static_cast<std::size_t>(components));
        for (double& c : tuple) c = real(what);
        return tupleMagnitudes(std::move(tuple), int(components))[0];
      };
      if (kind != DataKind::ElementNode) {
        sum[it->second] = magnitude();
        uses[it->second] = 1;
        continue;
      }
      const std::int64_t e = it->second, first = cells.offsets[e];
      const long long nodes = number(what);
      if (nodes != cells.offsets[e + 1] - first)
        throw fail(std::string(what) + " gives " + std::to_string(nodes) + " nodes for element " +
                   std::to_string(tag) + ", which has " +
                   std::to_string(cells.offsets[e + 1] - first));
      for (long long k = 0; k < nodes; ++k) {
        const std::int64_t node = cells.connectivity[first + k];
        sum[node] += magnitude();
        ++uses[node];
      }
    }
    a.values.resize(out);
    for (std::size_t i = 0; i < out; ++i) a.values[i] = uses[i] ? sum[i] / uses[i] : std::nan("");
    return a;
  }

  std::string file_, path_;
  std::ifstream in_;
  double version_ = 0;
  std::unordered_map<long long, std::int64_t> nodeIndex_, elementIndex_;
};

}  // namespace

UnstructuredCells readGmsh(const std::string& file, const std::string& jsonPath) {
  return GmshReader(file, jsonPath).read();
}

}  // namespace fieldray
