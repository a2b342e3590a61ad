// NRRD (`.nrrd`, detached `.nhdr`, multi-file data) through teem's libnrrd (Debian
// libteem-dev). The header is read first without data, so a header that claims more samples
// than its files can hold is refused before anything is allocated. Built into the readers
// module (readers_module.h): loadNrrdField calls it there.
#include <teem/nrrd.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "readers_impl.h"

namespace fieldray::readers {
namespace {
namespace fs = std::filesystem;

struct NrrdDeleter {
  void operator()(Nrrd* n) const { nrrdNuke(n); }
};
struct IoStateDeleter {
  void operator()(NrrdIoState* s) const { nrrdIoStateNix(s); }
};
using NrrdPtr = std::unique_ptr<Nrrd, NrrdDeleter>;

/// teem reports through its "biff" message stack; take (and free) the message.
std::string nrrdError() {
  char* message = biffGetDone(NRRD);
  std::string text = message ? message : "unknown error";
  std::free(message);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const auto last = text.rfind('\n');
  return last == std::string::npos ? text : text.substr(last + 1);  // the innermost cause
}

/// Bytes the data files of a header hold (the attached file itself when not detached).
std::uintmax_t dataBytes(const NrrdIoState& nio, const std::string& file) {
  std::error_code ec;
  const fs::path folder = fs::path(file).parent_path();
  std::uintmax_t total = 0;
  if (nio.dataFNFormat) {
    for (int i = nio.dataFNMin; nio.dataFNStep > 0 ? i <= nio.dataFNMax : i >= nio.dataFNMax;
         i += nio.dataFNStep) {
      char name[4096];
      std::snprintf(name, sizeof name, nio.dataFNFormat, i);
      const fs::path p = fs::path(name).is_absolute() ? fs::path(name) : folder / name;
      total += fs::file_size(p, ec);
      if (ec) throw InputError(p.string(), "", "cannot open the NRRD data file");
    }
  } else if (nio.dataFNArr && nio.dataFNArr->len > 0) {
    for (unsigned i = 0; i < nio.dataFNArr->len; ++i) {
      const fs::path name(nio.dataFN[i]);
      const fs::path p = name.is_absolute() ? name : folder / name;
      total += fs::file_size(p, ec);
      if (ec) throw InputError(p.string(), "", "cannot open the NRRD data file");
    }
  } else {
    total = fs::file_size(file, ec);
  }
  return total;
}

/// A `data file:` name format teem (and dataBytes) hand to printf: exactly one %d, %i,
/// %Nd or %0Nd (N < 100), no other conversion.
bool safeNameFormat(const std::string& format) {
  int conversions = 0;
  for (std::size_t i = 0; i < format.size(); ++i) {
    if (format[i] != '%') continue;
    std::size_t j = i + 1;
    if (j < format.size() && format[j] == '0') ++j;
    std::size_t digits = 0;
    while (j < format.size() && std::isdigit(static_cast<unsigned char>(format[j])) && digits < 3)
      ++j, ++digits;
    if (digits > 2 || j >= format.size() || (format[j] != 'd' && format[j] != 'i')) return false;
    ++conversions;
    i = j;
  }
  return conversions <= 1;
}

/// teem parses headers with fixed buffers and passes `data file:` formats to printf, so the
/// header text is checked here first: lines of reasonable length, printf formats that are one
/// integer conversion. (Header lines end at the first empty line, where attached data starts.)
void checkNrrdHeaderText(const std::string& file, const std::string& path) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  for (int n = 1; n <= 10000 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) return;
    if (line.size() > 1000)
      throw InputError(file, path,
                       "NRRD header line " + std::to_string(n) + " is longer than 1000 characters");
    const std::string key = "data file:";
    if (line.compare(0, key.size(), key) == 0 || line.compare(0, 9, "datafile:") == 0) {
      const std::string value = line.substr(line.find(':') + 1);
      if (value.find('%') != std::string::npos &&
          !safeNameFormat(value.substr(0, value.find(' ', value.find('%')))))
        throw InputError(file, path,
                         "NRRD \"data file:\" format must hold one %d (or %0Nd) and nothing "
                         "else printf would read: " +
                             value);
    }
  }
}

}  // namespace

GridField loadNrrd(const FieldDesc& desc) {
  const std::string path = desc.path + ".file";
  if (!fs::is_regular_file(desc.file)) throw InputError(desc.file, path, "cannot open file");
  checkNrrdHeaderText(desc.file, path);
  {
    // Header only: check the claimed size against what the files can hold.
    NrrdPtr header(nrrdNew());
    std::unique_ptr<NrrdIoState, IoStateDeleter> nio(nrrdIoStateNew());
    nio->skipData = AIR_TRUE;
    if (nrrdLoad(header.get(), desc.file.c_str(), nio.get()))
      throw InputError(desc.file, path, "cannot read NRRD: " + nrrdError());
    if (header->dim != 3)
      throw InputError(
          desc.file, path,
          "NRRD has " + std::to_string(header->dim) + " axes; fieldray reads 3D scalar volumes");
    double count = 1;
    for (unsigned a = 0; a < 3; ++a) {
      if (header->axis[a].size < 2)
        throw InputError(desc.file, path, "every axis needs at least 2 samples");
      count *= double(header->axis[a].size);
    }
    checkGridSamples(count, desc.file, path);
    const double need = count * double(nrrdTypeSize[header->type]);
    const double have = double(dataBytes(*nio, desc.file));
    // Raw data must be there byte for byte; deflate expands at most ~1032:1.
    const bool raw = nio->encoding == nrrdEncodingRaw;
    if (raw ? have < need : have * 1032 < need)
      throw InputError(desc.file, path,
                       "NRRD header claims " + std::to_string(std::uintmax_t(need)) +
                           " bytes of data, but its files hold " +
                           std::to_string(std::uintmax_t(have)));
  }
  NrrdPtr nrrd(nrrdNew());
  if (nrrdLoad(nrrd.get(), desc.file.c_str(), nullptr))
    throw InputError(desc.file, path, "cannot read NRRD data: " + nrrdError());
  if (nrrd->type == nrrdTypeBlock)
    throw InputError(desc.file, path, "NRRD of type block is not a scalar field");

  const int nx = int(nrrd->axis[0].size), ny = int(nrrd->axis[1].size),
            nz = int(nrrd->axis[2].size);
  GridField field;
  field.samples = DenseSamples(nx, ny, nz);
  float* out = field.samples.data();
  const std::size_t n = field.samples.size();
  for (std::size_t i = 0; i < n; ++i) out[i] = toSample(nrrdDLookup[nrrd->type](nrrd->data, i));
  field.extentMax = Vec3d(nx - 1, ny - 1, nz - 1);

  // `content` names the field, `sample units` its values' units.
  field.info = fieldInfoFromName(nrrd->content ? nrrd->content : "");
  if (nrrd->sampleUnits && *nrrd->sampleUnits)
    field.info.units = fieldInfoFromName(nrrd->sampleUnits).name;
  // Space directions and origin when the header has them, else per-axis spacings (or 1).
  bool directions = nrrd->spaceDim == 3;
  for (int a = 0; a < 3 && directions; ++a)
    for (int r = 0; r < 3; ++r) directions &= std::isfinite(nrrd->axis[a].spaceDirection[r]) != 0;
  if (directions) {
    for (int a = 0; a < 3; ++a)
      for (int r = 0; r < 3; ++r)
        field.worldFromIndex.linear(r, a) = nrrd->axis[a].spaceDirection[r];
    for (int r = 0; r < 3; ++r)
      field.worldFromIndex.offset[r] =
          std::isfinite(nrrd->spaceOrigin[r]) ? nrrd->spaceOrigin[r] : 0;
    // The anatomical spaces name the world's frame; LAS (rare) is RAS with x mirrored.
    if (nrrd->space == nrrdSpaceLeftPosteriorSuperior) field.info.frame = WorldFrame::LPS;
    if (nrrd->space == nrrdSpaceRightAnteriorSuperior) field.info.frame = WorldFrame::RAS;
    if (nrrd->space == nrrdSpaceLeftAnteriorSuperior) {
      for (int a = 0; a < 3; ++a) field.worldFromIndex.linear(0, a) *= -1;
      field.worldFromIndex.offset[0] *= -1;
      field.info.frame = WorldFrame::RAS;
      field.info.spaceNote = "left-anterior-superior, read as RAS with x negated";
    }
    if (std::abs(field.worldFromIndex.linear.det()) < 1e-300 ||
        !std::isfinite(field.worldFromIndex.linear.det()))
      throw InputError(desc.file, path, "NRRD space directions are degenerate");
  } else {
    Vec3d spacing(1, 1, 1);
    for (int a = 0; a < 3; ++a) {
      const double s = nrrd->axis[a].spacing;
      if (std::isfinite(s) && s != 0) spacing[a] = std::abs(s);
    }
    field.worldFromIndex = Affine::scaleTranslate(spacing, Vec3d(0, 0, 0));
  }
  // A left-handed space drawn as it is by a right-handed renderer is its mirror image (VTK's
  // head scan, whose header says so). Its coordinates stay as written (a mesh or clip given in
  // them still lines up); the cameras mirror the picture instead (CameraDesc::mirrored). No
  // anatomy is implied, so the frame stays unknown.
  if (nrrd->space == nrrdSpace3DLeftHanded) {
    field.info.leftHanded = true;
    field.info.spaceNote = "3D-left-handed: pictures are mirrored back (x runs along up x forward)";
  }
  normalizeGridSamples(field, desc);  // after the name and units: field.value auto reads them
  return field;
}

}  // namespace fieldray::readers
