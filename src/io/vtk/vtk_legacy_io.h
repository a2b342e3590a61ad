// The scalar types of legacy VTK files and their big-endian binary encoding, shared by the
// STRUCTURED_POINTS (vtk_field.cpp) and UNSTRUCTURED_GRID (mesh_vtk_legacy.cpp) readers.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>

namespace fieldray::vtk_legacy {

/// Bytes per value of a legacy type name (`float`, `vtktypeint64`, …); 0 if unknown.
inline std::size_t typeSize(const std::string& type) {
  if (type == "unsigned_char" || type == "char" || type == "vtktypeint8" || type == "vtktypeuint8")
    return 1;
  if (type == "short" || type == "unsigned_short" || type == "vtktypeint16" ||
      type == "vtktypeuint16")
    return 2;
  if (type == "int" || type == "unsigned_int" || type == "float" || type == "vtktypeint32" ||
      type == "vtktypeuint32")
    return 4;
  if (type == "long" || type == "unsigned_long" || type == "double" || type == "vtkIdType" ||
      type == "vtktypeint64" || type == "vtktypeuint64")
    return 8;
  return 0;
}

/// One big-endian value of `type` at p.
inline double decodeBigEndian(const std::string& type, const unsigned char* p) {
  unsigned char b[8];
  const std::size_t n = typeSize(type);
  std::reverse_copy(p, p + n, b);
  auto as = [&](auto v) {
    std::memcpy(&v, b, sizeof v);
    return double(v);
  };
  if (type == "unsigned_char" || type == "vtktypeuint8") return p[0];
  if (type == "char" || type == "vtktypeint8") return double(static_cast<signed char>(p[0]));
  if (type == "short" || type == "vtktypeint16") return as(std::int16_t());
  if (type == "unsigned_short" || type == "vtktypeuint16") return as(std::uint16_t());
  if (type == "int" || type == "vtktypeint32") return as(std::int32_t());
  if (type == "unsigned_int" || type == "vtktypeuint32") return as(std::uint32_t());
  if (type == "long" || type == "vtkIdType" || type == "vtktypeint64") return as(std::int64_t());
  if (type == "unsigned_long" || type == "vtktypeuint64") return as(std::uint64_t());
  if (type == "float") return as(float());
  return as(double());
}

}  // namespace fieldray::vtk_legacy
