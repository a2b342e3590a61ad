// A DICOM series (a folder of single-frame slices, or one multi-frame file) through GDCM
// (Debian libgdcm-dev). The slices are the files of one series (SeriesInstanceUID), sorted by
// their position along the slice normal (ImagePositionPatient · (row × column direction)), not
// by file name or instance number; the third index axis is the step between the first and last
// positions, so a tilted gantry's shear stays the affine it is. World: LPS millimetres, as
// DICOM's patient frame; values: RescaleSlope · stored + RescaleIntercept (Hounsfield units on
// CT). Every file is read once for its header and, for the chosen series, once for its pixels,
// and the lattice is checked against the grid limits before it is allocated.
#include <gdcmDataSet.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmPixelFormat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <vector>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"
#include "readers_impl.h"

namespace fieldray::readers {
namespace {
namespace fs = std::filesystem;

/// Most files a series folder may hold: beyond it the folder is not a series (a disk's root).
constexpr std::size_t kMaxDicomFiles = 20000;

/// A tag's text value, trimmed of DICOM's padding (spaces, NULs).
std::string tagText(const gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element) {
  const gdcm::Tag tag(group, element);
  if (!ds.FindDataElement(tag)) return "";
  const gdcm::ByteValue* value = ds.GetDataElement(tag).GetByteValue();
  if (!value || !value->GetPointer()) return "";
  std::string text(value->GetPointer(), value->GetLength());
  while (!text.empty() && (text.back() == ' ' || text.back() == '\0')) text.pop_back();
  text.erase(0, std::min(text.find_first_not_of(' '), text.size()));
  return text;
}

/// What one file says of its place in a series.
struct Slice {
  std::string file, seriesUid, seriesDescription, seriesNumber, modality, rescaleType;
  unsigned columns = 0, rows = 0, frames = 1;
  Vec3d position{0, 0, 0}, rowDirection{1, 0, 0}, columnDirection{0, 1, 0};
  double spacing[3] = {1, 1, 1};  ///< between columns, between rows, between frames
  double along = 0;               ///< position along the slice normal
};

bool readSlice(const std::string& file, Slice& slice, gdcm::ImageReader& reader) {
  reader.SetFileName(file.c_str());
  if (!reader.Read()) return false;
  const gdcm::Image& image = reader.GetImage();
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  slice.file = file;
  slice.seriesUid = tagText(ds, 0x0020, 0x000e);
  slice.seriesDescription = tagText(ds, 0x0008, 0x103e);
  slice.seriesNumber = tagText(ds, 0x0020, 0x0011);
  slice.modality = tagText(ds, 0x0008, 0x0060);
  slice.rescaleType = fieldInfoFromName(tagText(ds, 0x0028, 0x1054)).name;
  slice.columns = image.GetDimension(0);
  slice.rows = image.GetDimension(1);
  slice.frames = image.GetNumberOfDimensions() > 2 ? image.GetDimension(2) : 1;
  const double* origin = image.GetOrigin();
  const double* cosines = image.GetDirectionCosines();
  const double* spacing = image.GetSpacing();
  for (int a = 0; a < 3; ++a) {
    slice.position[a] = origin[a];
    slice.rowDirection[a] = cosines[a];
    slice.columnDirection[a] = cosines[3 + a];
    slice.spacing[a] = spacing[a];
  }
  return true;
}

std::string seriesLine(const std::string& uid, const std::vector<Slice>& slices) {
  const Slice& s = slices.front();
  return uid + " (series " + (s.seriesNumber.empty() ? "?" : s.seriesNumber) + ", " +
         std::to_string(slices.size()) + " files" +
         (s.seriesDescription.empty() ? "" : ", \"" + s.seriesDescription + "\"") + ")";
}

}  // namespace

GridField loadDicom(const FieldDesc& desc) {
  const std::string path = desc.path + ".file";
  auto fail = [&](const std::string& why) { return InputError(desc.file, path, why); };
  std::error_code ec;
  const bool folder = fs::is_directory(desc.file, ec);
  if (!folder && !fs::is_regular_file(desc.file, ec)) throw fail("cannot open file or folder");

  // The files to look at: the folder's, or the folder around the one file given.
  std::vector<std::string> files;
  const fs::path dir = folder ? fs::path(desc.file) : fs::path(desc.file).parent_path();
  for (fs::directory_iterator it(dir.empty() ? fs::path(".") : dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    files.push_back(it->path().string());
    if (files.size() > kMaxDicomFiles)
      throw fail("more than " + std::to_string(kMaxDicomFiles) +
                 " files in the folder: not one DICOM series");
  }
  if (ec) throw fail("cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());

  // Headers (GDCM reads a file whole; slices are small), grouped by series.
  std::map<std::string, std::vector<Slice>> series;
  std::string givenSeries = desc.series;
  {
    for (const std::string& file : files) {
      gdcm::ImageReader reader;
      Slice slice;
      if (!readSlice(file, slice, reader)) {
        if (!folder && fs::equivalent(file, desc.file, ec))
          throw fail("not a DICOM image GDCM can read");
        continue;  // DICOMDIR, notes, thumbnails: not slices
      }
      if (!folder && givenSeries.empty() && fs::equivalent(file, desc.file, ec))
        givenSeries = slice.seriesUid;
      series[slice.seriesUid].push_back(std::move(slice));
    }
  }
  if (series.empty())
    throw fail(folder ? "is a directory with no DICOM image in it (a DICOM series is a folder of "
                        "its slices)"
                      : "no DICOM image in its folder");
  std::vector<Slice>* chosen = nullptr;
  if (!givenSeries.empty()) {
    for (auto& [uid, slices] : series)
      if (uid == givenSeries || slices.front().seriesNumber == givenSeries) chosen = &slices;
    if (!chosen) {
      std::string list;
      for (const auto& [uid, slices] : series) list += "; " + seriesLine(uid, slices);
      throw InputError(desc.file, desc.path + ".series",
                       "no series \"" + givenSeries + "\" here: " + list.substr(2));
    }
  } else if (series.size() > 1) {
    std::string list;
    for (const auto& [uid, slices] : series) list += "; " + seriesLine(uid, slices);
    throw InputError(desc.file, desc.path + ".series",
                     "the folder holds " + std::to_string(series.size()) +
                         " series; field.series picks one (its UID or number): " + list.substr(2));
  } else {
    chosen = &series.begin()->second;
  }
  std::vector<Slice>& slices = *chosen;

  // One lattice: same size and orientation everywhere; sorted along the normal.
  const Slice& first = slices.front();
  const Vec3d normal = first.rowDirection.cross(first.columnDirection);
  if (!(normal.length() > 0.5)) throw fail("ImageOrientationPatient is missing or degenerate");
  const bool multiFrame = slices.size() == 1 && first.frames > 1;
  if (slices.size() > 1)
    for (const Slice& s : slices) {
      if (s.frames != 1)
        throw fail(s.file + ": a multi-frame file among single-frame slices of one series");
      if (s.columns != first.columns || s.rows != first.rows)
        throw fail(s.file + ": " + std::to_string(s.columns) + "×" + std::to_string(s.rows) +
                   " pixels, unlike the series' " + std::to_string(first.columns) + "×" +
                   std::to_string(first.rows));
      if ((s.rowDirection - first.rowDirection).length() > 1e-4 ||
          (s.columnDirection - first.columnDirection).length() > 1e-4)
        throw fail(s.file + ": ImageOrientationPatient differs from the rest of the series");
    }
  for (Slice& s : slices) s.along = s.position.dot(normal);
  std::sort(slices.begin(), slices.end(),
            [](const Slice& a, const Slice& b) { return a.along < b.along; });
  const std::size_t depth = multiFrame ? first.frames : slices.size();
  if (first.columns < 2 || first.rows < 2 || depth < 2)
    throw fail("the series is " + std::to_string(first.columns) + "×" + std::to_string(first.rows) +
               "×" + std::to_string(depth) + ": a volume needs at least 2 samples on every axis");
  for (std::size_t k = 1; k < slices.size(); ++k)
    if (!(slices[k].along - slices[k - 1].along > 1e-6))
      throw fail(slices[k].file + " and " + slices[k - 1].file +
                 " lie at the same position along the slice normal");
  if (slices.size() > 2) {
    // Uneven slice gaps (a missing file) would be drawn at the wrong depth: refused.
    const double step = (slices.back().along - slices.front().along) / double(slices.size() - 1);
    for (std::size_t k = 1; k < slices.size(); ++k)
      if (std::abs(slices[k].along - slices[k - 1].along - step) > 0.01 * step + 1e-6)
        throw fail("uneven slice spacing between " + slices[k - 1].file + " and " + slices[k].file +
                   " (a missing slice?): " + std::to_string(slices[k].along - slices[k - 1].along) +
                   " mm against " + std::to_string(step) + " mm on average");
  }
  const double count = double(first.columns) * double(first.rows) * double(depth);
  checkGridSamples(count, desc.file, path);

  GridField field;
  field.samples = DenseSamples(int(first.columns), int(first.rows), int(depth));
  const std::size_t plane = std::size_t(first.columns) * first.rows;
  std::vector<char> buffer;
  for (std::size_t s = 0; s < slices.size(); ++s) {
    gdcm::ImageReader reader;
    reader.SetFileName(slices[s].file.c_str());
    if (!reader.Read()) throw fail(slices[s].file + ": cannot be read a second time");
    const gdcm::Image& image = reader.GetImage();
    const gdcm::PixelFormat& format = image.GetPixelFormat();
    if (format.GetSamplesPerPixel() != 1)
      throw fail(slices[s].file + ": " + std::to_string(format.GetSamplesPerPixel()) +
                 " samples per pixel (colour): fieldray reads scalar images");
    const std::size_t frames = multiFrame ? depth : 1;
    buffer.resize(image.GetBufferLength());
    if (!image.GetBuffer(buffer.data()))
      throw fail(slices[s].file + ": pixel data cannot be decoded");
    const std::size_t need = plane * frames * format.GetPixelSize();
    if (buffer.size() < need)
      throw fail(slices[s].file + ": pixel data is " + std::to_string(buffer.size()) +
                 " bytes, the header implies " + std::to_string(need));
    const double slope =
        std::isfinite(image.GetSlope()) && image.GetSlope() != 0 ? image.GetSlope() : 1;
    const double intercept = std::isfinite(image.GetIntercept()) ? image.GetIntercept() : 0;
    float* out = field.samples.data() + s * plane;
    const std::size_t n = plane * frames;
    auto convert = [&](auto tag) {
      using T = decltype(tag);
      const T* in = reinterpret_cast<const T*>(buffer.data());
      for (std::size_t i = 0; i < n; ++i) out[i] = toSample(double(in[i]) * slope + intercept);
    };
    switch (format.GetScalarType()) {
      case gdcm::PixelFormat::UINT8:
        convert(std::uint8_t{});
        break;
      case gdcm::PixelFormat::INT8:
        convert(std::int8_t{});
        break;
      case gdcm::PixelFormat::UINT16:
        convert(std::uint16_t{});
        break;
      case gdcm::PixelFormat::INT16:
        convert(std::int16_t{});
        break;
      case gdcm::PixelFormat::UINT32:
        convert(std::uint32_t{});
        break;
      case gdcm::PixelFormat::INT32:
        convert(std::int32_t{});
        break;
      case gdcm::PixelFormat::FLOAT32:
        convert(float{});
        break;
      case gdcm::PixelFormat::FLOAT64:
        convert(double{});
        break;
      default:
        throw fail(slices[s].file + ": pixel format " + format.GetScalarTypeAsString() +
                   " is not supported");
    }
  }
  field.extentMax = Vec3d(first.columns - 1.0, first.rows - 1.0, double(depth - 1));
  // i runs along a row (the row direction, column spacing), j down the columns, k along the
  // sorted positions (or the frames' normal).
  const Vec3d kStep =
      multiFrame ? normal * first.spacing[2]
                 : (slices.back().position - slices.front().position) / double(slices.size() - 1);
  const Vec3d axes[3] = {first.rowDirection * first.spacing[0],
                         first.columnDirection * first.spacing[1], kStep};
  for (int a = 0; a < 3; ++a)
    for (int r = 0; r < 3; ++r) field.worldFromIndex.linear(r, a) = axes[a][r];
  field.worldFromIndex.offset = slices.front().position;
  field.info.frame = WorldFrame::LPS;
  // The values' name and units: the series' description, and Hounsfield units for a rescaled
  // CT (RescaleType names others).
  field.info.name =
      fieldInfoFromName(first.seriesDescription.empty() ? first.modality : first.seriesDescription)
          .name;
  field.info.units = !first.rescaleType.empty() ? first.rescaleType
                     : first.modality == "CT"   ? "HU"
                                                : "";
  normalizeGridSamples(field, desc);  // after the name and units: field.value auto reads them
  return field;
}

}  // namespace fieldray::readers
