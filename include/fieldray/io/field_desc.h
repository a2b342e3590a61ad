// FieldDesc: the plain-data description of a field block (docs/design.md §5): its type, its
// file and how to read it, or the analytic definition. Parsed by scene/scene_parse, read by
// the loaders of io/.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fieldray/field/field_info.h"
#include "fieldray/math/geometry.h"

namespace fieldray {

enum class SampleType { UInt8, Int16, UInt16, Int32, Float32, Float64 };

struct PointCharge {
  Vec3d position;
  double charge = 1;
};

struct FieldDesc {
  enum class Type { Vdb, Raw, Charges, Nrrd, Vtk, Vti, Segy, Mhd, Nifti, Dicom, Mesh };
  /// What of the raw values becomes ρ: the values, their magnitude, a seismic trace's
  /// envelope (segy only), or the magnitude when the field is a signed amplitude
  /// (signedAmplitude, field_info.h) and the values otherwise: a quick look's choice.
  enum class Value { Raw, Abs, Envelope, Auto };
  Type type = Type::Charges;
  std::string path = "field";  ///< JSON path of the block, for errors
  std::string file;            ///< resolved against the scene's folder (vdb, raw)
  std::string grid;            ///< vdb: grid name; empty = first float grid
  std::string array;           ///< vtk, vti, mesh: array name; empty = the first
  std::string series;          ///< dicom: SeriesInstanceUID or series number
  Value value = Value::Raw;    ///< `field.value`: raw values → ρ's values
  bool denseVdb = false;       ///< vdb: `"storage": "dense"` (default: leaves in place)
  std::optional<ValueRange> range;
  std::optional<WorldFrame> frame;  ///< `field.frame`: overrides the frame the file states
  /// A slab of the field (fieldray-mpi): holding no finite sample is not an error, and Auto
  /// reads as Raw: the ranks decide both for the whole field (mpi/finite_agreement).
  bool slab = false;
  /// What NaN and −inf (lo) and +inf (hi) become: the whole field's finite extremes, where a
  /// slab's own are not (fieldray-mpi). None: the loaded samples' own.
  std::optional<ValueRange> nonFiniteAs;
  /// Knots (v, ρ) of a piecewise-linear transfer function; replaces the range when given.
  std::vector<std::pair<double, double>> transfer;
  // raw
  std::array<long long, 3> dims{0, 0, 0};
  SampleType sampleType = SampleType::Float32;
  bool bigEndian = false;
  std::uintmax_t byteOffset = 0;  ///< raw: bytes before the first sample (MetaImage .mha)
  Vec3d spacing{1, 1, 1}, origin{0, 0, 0};
  bool spacingGiven = false;  ///< segy: the scene's field.spacing (else the trace headers')
  // charges
  std::vector<PointCharge> charges;
  Vec3d boxMin{-1, -1, -1}, boxMax{1, 1, 1};
};

/// One entry of `field.attributes` (docs/design.md §1b): a further field sampled on the same
/// rays, from its raw values. `{"grid": …}` and `{"array": …}` become the density's own
/// description with that grid or array; a whole field description stands on its own lattice.
struct AttributeDesc {
  std::string name;  ///< the key: properties are name.peak and name.mean
  FieldDesc field;   ///< field.path is the entry's JSON path (field.attributes.name)
};

}  // namespace fieldray
