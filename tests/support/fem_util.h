// Finite-element meshes the tests build and write themselves, in every format fieldray reads:
// legacy VTK (ASCII, binary), VTK XML .vtu (ascii, base64, zlib, appended raw) and Gmsh
// 2.2 / 4.1.
#pragma once

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "fieldray/scene/scene_desc.h"

namespace fieldray::test {

struct FemMesh {
  std::vector<Vec3d> points;
  std::vector<std::vector<std::int64_t>> cells;
  std::vector<int> types;      ///< VTK cell types
  std::vector<double> values;  ///< per point (or per cell when perCell)
  bool perCell = false;
  std::string name = "f";
};

inline double volume6(const Vec3d& a, const Vec3d& b, const Vec3d& c, const Vec3d& d) {
  return (b - a).cross(c - a).dot(d - a);
}

/// Voxel cubes of side h on an n[0]×n[1]×n[2] lattice starting at `origin`, each split into the
/// six Kuhn tets along its main diagonal (a conforming mesh), keeping the cubes `keep` accepts.
/// Point values are field(position).
inline FemMesh kuhnMesh(std::array<int, 3> n, double h, const Vec3d& origin,
                        const std::function<double(const Vec3d&)>& field,
                        const std::function<bool(int, int, int)>& keep = {}) {
  FemMesh m;
  auto id = [&](int i, int j, int k) {
    return std::int64_t((k * (n[1] + 1) + j) * (n[0] + 1) + i);
  };
  for (int k = 0; k <= n[2]; ++k)
    for (int j = 0; j <= n[1]; ++j)
      for (int i = 0; i <= n[0]; ++i) {
        m.points.push_back(origin + Vec3d(i, j, k) * h);
        m.values.push_back(field(m.points.back()));
      }
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        if (keep && !keep(i, j, k)) continue;
        for (const auto& p : perms) {
          int c[3] = {i, j, k};
          std::vector<std::int64_t> tet = {id(c[0], c[1], c[2])};
          for (int a : p) {
            ++c[a];
            tet.push_back(id(c[0], c[1], c[2]));
          }
          if (volume6(m.points[tet[0]], m.points[tet[1]], m.points[tet[2]], m.points[tet[3]]) < 0)
            std::swap(tet[2], tet[3]);
          m.cells.push_back(tet);
          m.types.push_back(10);
        }
      }
  return m;
}

inline void putBigEndian(std::string& out, const void* p, std::size_t n) {
  const auto* b = static_cast<const unsigned char*>(p);
  for (std::size_t i = n; i-- > 0;) out.push_back(char(b[i]));
}

inline std::string legacyVtk(const FemMesh& m, bool binary) {
  std::ostringstream s;
  s.precision(17);
  s << "# vtk DataFile Version 3.0\ntest mesh\n"
    << (binary ? "BINARY" : "ASCII") << "\nDATASET UNSTRUCTURED_GRID\n";
  std::string payload;
  auto doubles = [&](const std::vector<double>& v) {
    if (!binary) {
      for (double x : v) s << x << "\n";
      return;
    }
    payload.clear();
    for (double x : v) putBigEndian(payload, &x, 8);
    s << payload << "\n";
  };
  auto ints = [&](const std::vector<std::int32_t>& v) {
    if (!binary) {
      for (auto x : v) s << x << "\n";
      return;
    }
    payload.clear();
    for (auto x : v) putBigEndian(payload, &x, 4);
    s << payload << "\n";
  };
  std::vector<double> xyz;
  for (const Vec3d& p : m.points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  s << "POINTS " << m.points.size() << " double\n";
  doubles(xyz);
  std::vector<std::int32_t> list, types(m.types.begin(), m.types.end());
  for (const auto& c : m.cells) {
    list.push_back(std::int32_t(c.size()));
    list.insert(list.end(), c.begin(), c.end());
  }
  s << "CELLS " << m.cells.size() << " " << list.size() << "\n";
  ints(list);
  s << "CELL_TYPES " << m.types.size() << "\n";
  ints(types);
  s << (m.perCell ? "CELL_DATA " : "POINT_DATA ") << m.values.size() << "\nSCALARS " << m.name
    << " double 1\nLOOKUP_TABLE default\n";
  doubles(m.values);
  return s.str();
}

inline std::string base64(const std::string& bytes) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t v = std::uint32_t(static_cast<unsigned char>(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= std::uint32_t(static_cast<unsigned char>(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 2]);
    out.push_back(digits[(v >> 18) & 63]);
    out.push_back(digits[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? digits[(v >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? digits[v & 63] : '=');
  }
  return out;
}

enum class VtuMode { Ascii, Base64, Zlib, Appended };

/// A .vtu in one of the encodings (little-endian, UInt32 headers; zlib in blocks of 64 bytes
/// so that several blocks are exercised).
inline std::string vtu(const FemMesh& m, VtuMode mode) {
  std::string appended;
  auto raw = [](const auto& v) {
    return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
  };
  auto u32 = [](std::uint32_t x) { return std::string(reinterpret_cast<const char*>(&x), 4); };
  auto array = [&](const std::string& name, const std::string& type, int components,
                   const std::string& bytes, const std::string& ascii) {
    std::string head = "<DataArray type=\"" + type + "\" Name=\"" + name +
                       "\" NumberOfComponents=\"" + std::to_string(components) + "\" ";
    switch (mode) {
      case VtuMode::Ascii:
        return head + "format=\"ascii\">" + ascii + "</DataArray>\n";
      case VtuMode::Base64:
        return head + "format=\"binary\">" + base64(u32(std::uint32_t(bytes.size())) + bytes) +
               "</DataArray>\n";
      case VtuMode::Zlib: {
        const std::size_t block = 64, blocks = (bytes.size() + block - 1) / block;
        std::string header = u32(std::uint32_t(blocks)) + u32(block) +
                             u32(std::uint32_t(bytes.size() % block)),
                    data;
        for (std::size_t b = 0; b < blocks; ++b) {
          const std::string part = bytes.substr(b * block, block);
          uLongf size = compressBound(uLong(part.size()));
          std::string z(size, '\0');
          compress(reinterpret_cast<Bytef*>(&z[0]), &size,
                   reinterpret_cast<const Bytef*>(part.data()), uLong(part.size()));
          z.resize(size);
          header += u32(std::uint32_t(size));
          data += z;
        }
        return head + "format=\"binary\">" + base64(header) + base64(data) + "</DataArray>\n";
      }
      case VtuMode::Appended: {
        const std::string offset = std::to_string(appended.size());
        appended += u32(std::uint32_t(bytes.size())) + bytes;
        return head + "format=\"appended\" offset=\"" + offset + "\"/>\n";
      }
    }
    return std::string();
  };
  auto text = [](const auto& v) {
    std::ostringstream s;
    s.precision(17);
    for (auto x : v) s << +x << " ";
    return s.str();
  };
  std::vector<double> xyz;
  for (const Vec3d& p : m.points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  std::vector<std::int64_t> conn, offsets;
  for (const auto& c : m.cells) {
    conn.insert(conn.end(), c.begin(), c.end());
    offsets.push_back(std::int64_t(conn.size()));
  }
  std::vector<std::uint8_t> types(m.types.begin(), m.types.end());
  std::string body;
  body += "<Points>" + array("Points", "Float64", 3, raw(xyz), text(xyz)) + "</Points>\n<Cells>";
  body += array("connectivity", "Int64", 1, raw(conn), text(conn));
  body += array("offsets", "Int64", 1, raw(offsets), text(offsets));
  body += array("types", "UInt8", 1, raw(types), text(types)) + "</Cells>\n";
  const std::string data = array(m.name, "Float64", 1, raw(m.values), text(m.values));
  body +=
      m.perCell ? "<CellData>" + data + "</CellData>\n" : "<PointData>" + data + "</PointData>\n";
  std::string out =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt32\"";
  if (mode == VtuMode::Zlib) out += " compressor=\"vtkZLibDataCompressor\"";
  out += ">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"" + std::to_string(m.points.size()) +
         "\" NumberOfCells=\"" + std::to_string(m.cells.size()) + "\">\n" + body +
         "</Piece>\n</UnstructuredGrid>\n";
  if (mode == VtuMode::Appended)
    out += "<AppendedData encoding=\"raw\">\n_" + appended + "\n</AppendedData>\n";
  return out + "</VTKFile>\n";
}

/// Gmsh ASCII, node tags 10, 11, … and element tags 100, 101, … (tags are not indices).
inline std::string gmsh(const FemMesh& m, bool v41) {
  auto gmshType = [](int vtk) {
    return vtk == 10 ? 4 : vtk == 12 ? 5 : vtk == 13 ? 6 : vtk == 14 ? 7 : vtk == 24 ? 11 : 0;
  };
  std::ostringstream s;
  s.precision(17);
  s << "$MeshFormat\n" << (v41 ? "4.1" : "2.2") << " 0 8\n$EndMeshFormat\n";
  s << "$Nodes\n";
  if (v41) {
    s << "1 " << m.points.size() << " 10 " << 9 + m.points.size() << "\n3 1 0 " << m.points.size()
      << "\n";
    for (std::size_t i = 0; i < m.points.size(); ++i) s << 10 + i << "\n";
    for (const Vec3d& p : m.points) s << p.x() << " " << p.y() << " " << p.z() << "\n";
  } else {
    s << m.points.size() << "\n";
    for (std::size_t i = 0; i < m.points.size(); ++i)
      s << 10 + i << " " << m.points[i].x() << " " << m.points[i].y() << " " << m.points[i].z()
        << "\n";
  }
  s << "$EndNodes\n$Elements\n";
  if (v41) {
    // One block per cell keeps mixed types simple.
    s << m.cells.size() << " " << m.cells.size() << " 100 " << 99 + m.cells.size() << "\n";
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      s << "3 1 " << gmshType(m.types[c]) << " 1\n" << 100 + c;
      for (auto n : m.cells[c]) s << " " << 10 + n;
      s << "\n";
    }
  } else {
    s << m.cells.size() << "\n";
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      s << 100 + c << " " << gmshType(m.types[c]) << " 2 0 1";
      for (auto n : m.cells[c]) s << " " << 10 + n;
      s << "\n";
    }
  }
  s << "$EndElements\n";
  const char* block = m.perCell ? "ElementData" : "NodeData";
  s << "$" << block << "\n1\n\"" << m.name << "\"\n1\n0.0\n3\n0\n1\n" << m.values.size() << "\n";
  for (std::size_t i = 0; i < m.values.size(); ++i)
    s << (m.perCell ? 100 : 10) + i << " " << m.values[i] << "\n";
  s << "$End" << block << "\n";
  return s.str();
}

}  // namespace fieldray::test
