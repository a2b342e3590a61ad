// NIfTI-1 and NIfTI-2 (`.nii`, `.nii.gz`, `.hdr`/`.img` pairs) through niftilib (Debian
// libnifti2-dev, whose reader takes both versions). The header is read first without data, so
// a header that claims more samples than fieldray holds, or than an uncompressed file has, is
// refused before anything is allocated. Geometry as the standard orders it: the sform when its
// code is set, else the qform, else pixdim alone (Analyze's, no stated orientation); world is
// RAS+ millimetres. Values are the physical ones: scl_slope and scl_inter applied.
#include <nifti2_io.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "fieldray/io/formats.h"
#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "readers_impl.h"

namespace fieldray::readers {
namespace {
namespace fs = std::filesystem;

struct NiftiDeleter {
  void operator()(nifti_image* image) const { nifti_image_free(image); }
};
using NiftiPtr = std::unique_ptr<nifti_image, NiftiDeleter>;

/// One voxel of niftilib's buffer (native byte order after loading) as a double.
double voxelValue(const void* data, int datatype, std::size_t i) {
  switch (datatype) {
    case DT_UINT8:
      return static_cast<const std::uint8_t*>(data)[i];
    case DT_INT8:
      return static_cast<const std::int8_t*>(data)[i];
    case DT_INT16:
      return static_cast<const std::int16_t*>(data)[i];
    case DT_UINT16:
      return static_cast<const std::uint16_t*>(data)[i];
    case DT_INT32:
      return static_cast<const std::int32_t*>(data)[i];
    case DT_UINT32:
      return static_cast<const std::uint32_t*>(data)[i];
    case DT_INT64:
      return double(static_cast<const std::int64_t*>(data)[i]);
    case DT_UINT64:
      return double(static_cast<const std::uint64_t*>(data)[i]);
    case DT_FLOAT32:
      return static_cast<const float*>(data)[i];
    case DT_FLOAT64:
      return static_cast<const double*>(data)[i];
    default:
      return 0;
  }
}

bool scalarType(int datatype) {
  for (int t : {DT_UINT8, DT_INT8, DT_INT16, DT_UINT16, DT_INT32, DT_UINT32, DT_INT64, DT_UINT64,
                DT_FLOAT32, DT_FLOAT64})
    if (datatype == t) return true;
  return false;
}

bool gzipped(const std::string& file) {
  const std::string ext = lowerExtension(file);
  return ext == ".gz";
}

}  // namespace

GridField loadNifti(const FieldDesc& desc) {
  const std::string path = desc.path + ".file";
  auto fail = [&](const std::string& why) { return InputError(desc.file, path, why); };
  if (!fs::is_regular_file(desc.file)) throw fail("cannot open file");
  nifti_set_debug_level(0);  // niftilib prints its complaints otherwise; ours name the file
  NiftiPtr image(nifti_image_read(desc.file.c_str(), 0));
  if (!image) throw fail("not a readable NIfTI-1 or NIfTI-2 header");
  const std::int64_t n[3] = {image->nx, image->ny, image->nz};
  for (int a = 0; a < 3; ++a)
    if (n[a] < 2 || n[a] > (1 << 20))
      throw fail("NIfTI dim[" + std::to_string(a + 1) + "] = " + std::to_string(n[a]) +
                 ": every axis needs 2 to 2^20 samples (a 3D volume)");
  for (int d = 4; d <= 7; ++d)
    if (image->dim[0] >= d && image->dim[d] > 1)
      throw fail("NIfTI dim[" + std::to_string(d) + "] = " + std::to_string(image->dim[d]) +
                 ": the file holds more than one 3D volume (fieldray reads one)");
  if (!scalarType(image->datatype))
    throw fail(std::string("NIfTI datatype ") + nifti_datatype_string(image->datatype) +
               " is not a real scalar");
  const double count = double(n[0]) * double(n[1]) * double(n[2]);
  checkGridSamples(count, desc.file, path);
  if (!gzipped(image->iname ? image->iname : desc.file)) {
    std::error_code ec;
    const double have = double(fs::file_size(image->iname ? image->iname : desc.file, ec));
    const double need = double(image->iname_offset) + count * double(image->nbyper);
    if (ec || have < need)
      throw fail("NIfTI header claims " + std::to_string(std::uintmax_t(need)) +
                 " bytes of data, but the file holds " + std::to_string(std::uintmax_t(have)));
  }
  if (nifti_image_load(image.get()) != 0 || !image->data)
    throw fail("NIfTI data is truncated or unreadable");

  // Geometry, before the samples: a header's map that is singular or not finite is bad input.
  Affine worldFromIndex;
  const bool sform = image->sform_code > 0, qform = !sform && image->qform_code > 0;
  if (sform || qform) {
    const nifti_dmat44& m = sform ? image->sto_xyz : image->qto_xyz;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) worldFromIndex.linear(r, c) = m.m[r][c];
      worldFromIndex.offset[r] = m.m[r][3];
    }
  } else {
    const double d[3] = {image->dx, image->dy, image->dz};
    Vec3d spacing(1, 1, 1);
    for (int a = 0; a < 3; ++a)
      if (std::isfinite(d[a]) && d[a] != 0) spacing[a] = std::abs(d[a]);
    worldFromIndex = Affine::scaleTranslate(spacing, Vec3d(0, 0, 0));
  }
  const double det = worldFromIndex.linear.det();
  bool finite = std::isfinite(det) && det != 0;
  for (int r = 0; r < 3; ++r) finite &= std::isfinite(worldFromIndex.offset[r]) != 0;
  if (!finite)
    throw fail(std::string("NIfTI ") +
               (sform   ? "sform"
                : qform ? "qform"
                        : "pixdim") +
               " is singular or not finite");

  // scl_slope = 0 means "no scaling" (the standard); a non-finite one is not a scaling either.
  const bool scaled =
      image->scl_slope != 0 && std::isfinite(image->scl_slope) && std::isfinite(image->scl_inter);
  const double slope = scaled ? image->scl_slope : 1, inter = scaled ? image->scl_inter : 0;
  GridField field;
  field.samples = DenseSamples(int(n[0]), int(n[1]), int(n[2]));
  float* out = field.samples.data();
  const std::size_t total = field.samples.size();
  for (std::size_t i = 0; i < total; ++i)
    out[i] = toSample(voxelValue(image->data, image->datatype, i) * slope + inter);
  field.extentMax = Vec3d(double(n[0] - 1), double(n[1] - 1), double(n[2] - 1));
  field.worldFromIndex = worldFromIndex;
  // Every NIfTI space code (scanner, aligned, Talairach, MNI, template) is RAS+; pixdim alone
  // states no orientation.
  field.info.frame = sform || qform ? WorldFrame::RAS : WorldFrame::Unknown;
  normalizeGridSamples(field, desc);  // after the name and units: field.value auto reads them
  return field;
}

}  // namespace fieldray::readers
