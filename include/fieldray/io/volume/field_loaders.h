// Loaders that turn a FieldDesc into a renderable field, in the data's own world coordinates
// (the scene builder applies the fit afterwards). They open data files; errors name the file
// and the JSON path of the block that asked for it. Value ranges default to the data's
// finite min and max.
#pragma once

#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "fieldray/field/charges_field.h"
#include "fieldray/field/grid_field.h"
#include "fieldray/field/tet_mesh_field.h"
#include "fieldray/io/mesh/tet_mesh_files.h"

namespace fieldray {

/// The grid loader of desc.type (raw, vdb, nrrd, vtk, vti, segy, mhd); InputError otherwise.
GridField loadGridField(const FieldDesc& desc);

/// Throws InputError when the field's file is a folder or not a regular file (a device, a
/// FIFO: /dev/zero would be read forever); a missing file is left to the readers' messages.
void checkFieldFile(const FieldDesc& desc);

/// The most lattice samples a grid field may hold (4 bytes each; indices stay in 32 bits).
constexpr double kMaxGridSamples = 1.5e9;

/// Throws InputError(file, jsonPath, …) unless a lattice of `samples` float32 samples is within
/// kMaxGridSamples and the memory budget (util/memory_budget.h); called before allocating.
void checkGridSamples(double samples, const std::string& file, const std::string& jsonPath);

/// Dense samples from a raw file (docs/design.md §5 `raw`). Non-finite samples: NaN and −Inf read
/// as the data's finite minimum, +Inf as its finite maximum.
GridField loadRawField(const FieldDesc& desc);
/// Only z-slices k0 … k1 of a raw file (a byte range: docs/design.md §12), placed where the whole
/// lattice has them, with the whole lattice's extent; the range is the slab's own.
GridField loadRawFieldSlices(const FieldDesc& desc, int k0, int k1);

/// Dense samples of desc's dims and dtype decoded from memory (decompressed data); the
/// byte count must match exactly.
GridField rawFieldFromBytes(const FieldDesc& desc, const unsigned char* bytes, std::size_t size);

/// Reads a raw file (desc as for loadRawField) in slabs of `depth` z-slices, front to back:
/// next() gives z0, the slab's depth n and n·Nx·Ny floats, x fastest; false at the end.
/// Nothing larger than one slab is held.
class RawSlabReader {
 public:
  RawSlabReader(const FieldDesc& desc, int depth);
  bool next(int& z0, int& n, std::vector<float>& values);

 private:
  FieldDesc desc_;
  int depth_;
  std::size_t bytesPer_ = 4, slice_ = 0;
  long long z_ = 0;
  std::ifstream in_;
  std::vector<unsigned char> bytes_;
};

/// The end of every raw load: normalisation, the spacing/origin map and the extent.
void finishRawField(GridField& field, const FieldDesc& desc);

/// A scalar volume from NRRD (`.nrrd`, `.nhdr` with detached or multi-file data, raw or gzip,
/// every scalar type and endianness): spacings, or space directions and origin. Read by teem
/// in the readers module (readers_module.h).
GridField loadNrrdField(const FieldDesc& desc);

/// NIfTI-1 or NIfTI-2 (`.nii`, `.nii.gz`, `.hdr`/`.img`), one 3D volume of any real scalar
/// type: sform (code > 0), else qform, else pixdim; world RAS+ mm; scl_slope/scl_inter
/// applied. Read by niftilib in the readers module (readers_module.h).
GridField loadNiftiField(const FieldDesc& desc);

/// A DICOM series: `desc.file` a folder of one series (or of several, `desc.series` picking
/// one by UID or number) or any file of it; slices sorted along their normal; world LPS mm;
/// values rescaled (RescaleSlope, RescaleIntercept). Read by GDCM in the readers module.
GridField loadDicomField(const FieldDesc& desc);

/// Legacy VTK STRUCTURED_POINTS (ASCII or binary), array by name; a vector array (VECTORS,
/// NORMALS, SCALARS of several components) renders as its magnitude.
GridField loadVtkField(const FieldDesc& desc);

/// A point array of a structured VTK file, as `info` lists it: its magnitude's range.
struct VtkGridArray {
  std::string name;
  int components = 1;
  double lo = 0, hi = 0;
};
/// Every point array of a legacy STRUCTURED_POINTS file (the whole file is read), in order.
std::vector<VtkGridArray> listVtkFieldArrays(const FieldDesc& desc);
/// Every point array of a `.vti` file (the first piece's), in order.
std::vector<VtkGridArray> listVtiFieldArrays(const FieldDesc& desc);

/// VTK XML image data (`.vti`): ascii, base64 or zlib arrays, inline or appended; point data
/// by name (default: the PointData's Scalars, else the first); Origin, Spacing, Direction.
GridField loadVtiField(const FieldDesc& desc);

/// Post-stack 3D SEG-Y (libsegyio, in the readers module): i = crossline, j = inline,
/// k = sample.
/// Lattice indices [lo, hi] along one axis (0: crossline, 1: inline, 2: sample) that a loader
/// reads, chosen from the lattice's geometry once the headers are read (docs/design.md §12).
struct LatticeWindow {
  int axis = 2, lo = 0, hi = 0;
};
using LatticeWindowFn =
    std::function<std::optional<LatticeWindow>(const Affine& worldFromIndex, const int dims[3])>;
/// With `window`: only the traces (inline or crossline ranges) or the samples of the window are
/// read; the field keeps the whole cube's extent.
GridField loadSegyField(const FieldDesc& desc, const LatticeWindowFn& window = {});

/// A SEG-Y cube's survey geometry from its headers (`fieldray info`).
struct SegyGeometry {
  struct Lines {
    int first = 0, last = 0, count = 0;  ///< line numbers as the trace headers give them
  };
  Lines inlines, crosslines;
  int samples = 0, format = 0;  ///< samples per trace; the binary header's sample format code
  bool inlineSorted = true;     ///< traces ordered inline by inline (else crossline)
  double sampleInterval = 0;    ///< µs (time) or the depth unit × 1000; 0 when unknown
  int measurement = 0;          ///< binary header 3255: 1 metres, 2 feet, 0 unknown
  /// Bin sizes in coordinate units from the corner traces' CDP (else source) positions, and
  /// the lattice spacing they make with the sample interval: none when the headers hold no
  /// coordinates or no interval.
  double binCrossline = 0, binInline = 0;
  std::optional<Vec3d> headerSpacing;
};
SegyGeometry readSegyGeometry(const FieldDesc& desc);

/// A MetaImage header as a raw description of its samples (file, offset, dims, type, byte
/// order, spacing, origin), and whether the samples are zlib-compressed.
/// The header's geometry is worldFromIndex (Offset + TransformMatrix · diag(ElementSpacing));
/// the raw description carries only the spacing and offset, so a reader of the raw samples
/// alone (a slab, a streamed convert) may use it only when `axisAligned`.
struct MhdData {
  FieldDesc raw;
  bool compressed = false;
  Affine worldFromIndex;
  bool axisAligned = true;                 ///< TransformMatrix is the identity (or absent)
  WorldFrame frame = WorldFrame::Unknown;  ///< LPS when the header gives an orientation
};
MhdData readMhdHeader(const FieldDesc& desc);

/// MetaImage `.mhd` (detached data file) or `.mha` (data after the header), raw or zlib
/// (CompressedData = True).
GridField loadMhdField(const FieldDesc& desc);

/// A float grid from a .vdb file (docs/design.md §2). Level sets become fog volumes. Non-finite
/// values: as for raw files, against the finite min and max of the active values.
GridField loadVdbField(const FieldDesc& desc);

/// The same grid read in place from its leaves (leaf_samples.h): the memory of its VDB tree.
/// A slab of a sparse VDB for one rank (docs/design.md §12): only the voxels in a world box are
/// read (OpenVDB's clipped readGrid), and the field keeps the whole grid's index extent.
struct VdbClip {
  Vec3d worldMin, worldMax;    ///< the box read (slab and ghost layer)
  Vec3d extentMin, extentMax;  ///< the whole grid's extent, index space (VdbTopology)
};
SparseGridField loadSparseVdbField(const FieldDesc& desc, const VdbClip* clip = nullptr);

/// What a split needs of a sparse VDB before its values are read (a delay-loaded read: the
/// tree's topology): the extent, the map, and the active voxels per leaf (and active tile) at
/// their world centres. nullopt for grids that are read whole (level sets, frustum maps).
struct VdbTopology {
  Vec3d extentMin, extentMax;  ///< index space, as the loader's extent
  Affine worldFromIndex;
  double voxelSize = 1;
  std::vector<Vec3d> leafCentres;   ///< world
  std::vector<double> leafWeights;  ///< active voxels
};
std::optional<VdbTopology> readVdbTopology(const FieldDesc& desc);

/// The analytic point-charge potential in its box. Default range: the finite min and max of
/// the potential on a 65³ lattice over the box.
ChargesField makeChargesField(const FieldDesc& desc);

/// A value as a float32 sample, as every grid holds them: a finite value beyond float32's
/// range saturates to ±FLT_MAX (a cast made a float64 1e300 +inf, which then read as "no
/// finite sample"); ±inf and NaN stay as they are, for normalizeGridSamples.
inline float toSample(double v) {
  constexpr double top = std::numeric_limits<float>::max();
  return v > top && v < HUGE_VAL ? float(top) : v < -top && v > -HUGE_VAL ? -float(top) : float(v);
}

/// The data's finite min and max over `values` (count values); false if none is finite.
/// With `nonFinite`, also counts the values that are not finite, in the same pass.
bool finiteMinMax(const float* values, std::size_t count, double& lo, double& hi,
                  std::uint64_t* nonFinite = nullptr);

/// Replaces NaN and −Inf by lo, +Inf by hi (the data's finite extremes).
void replaceNonFinite(float* values, std::size_t count, double lo, double hi);

/// The end of every grid loader: non-finite samples counted (field.info.nonFinite) and
/// replaced by the finite extremes or desc.nonFiniteAs (InputError naming desc.file when there
/// is none, unless desc.slab), the magnitude taken where magnitudeOf says, and the field's
/// valueRange set to the samples' finite min and max. (desc.range is the view's business: it
/// never changes a load.)
void normalizeGridSamples(GridField& field, const FieldDesc& desc);

/// Whether desc.value makes ρ from |v| for a field whose finite raw values span [lo, hi].
bool magnitudeOf(const FieldDesc& desc, double lo, double hi, const FieldInfo& info);
/// Records in `info` that the values are magnitudes: the caption's name becomes |name|.
void markMagnitude(FieldInfo& info);

}  // namespace fieldray
