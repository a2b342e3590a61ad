#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"

namespace fieldray {
namespace {

std::size_t sampleBytes(SampleType t) {
  switch (t) {
    case SampleType::UInt8:
      return 1;
    case SampleType::Int16:
    case SampleType::UInt16:
      return 2;
    case SampleType::Int32:
    case SampleType::Float32:
      return 4;
    case SampleType::Float64:
      return 8;
  }
  return 1;
}

template <class T>
T decode(const unsigned char* p, bool swap) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return v;
}

float decodeSample(SampleType t, const unsigned char* p, bool swap) {
  switch (t) {
    case SampleType::UInt8:
      return p[0];
    case SampleType::Int16:
      return float(decode<std::int16_t>(p, swap));
    case SampleType::UInt16:
      return float(decode<std::uint16_t>(p, swap));
    case SampleType::Int32:
      return float(decode<std::int32_t>(p, swap));
    case SampleType::Float32:
      return decode<float>(p, swap);
    case SampleType::Float64:
      return toSample(decode<double>(p, swap));
  }
  return 0;
}

/// The file of desc, checked to hold exactly `need` bytes of samples after desc.byteOffset
/// (a MetaImage .mha header may precede them), positioned at the first sample.
std::ifstream openSamples(const FieldDesc& desc, std::uintmax_t need) {
  const std::string filePath = desc.path + ".file";
  std::error_code ec;
  const std::uintmax_t have = std::filesystem::file_size(desc.file, ec);
  if (ec) throw InputError(desc.file, filePath, "cannot open file: " + ec.message());
  if (have < desc.byteOffset || have - desc.byteOffset != need)
    throw InputError(desc.file, desc.path + ".dims",
                     "file holds " +
                         std::to_string(have - std::min<std::uintmax_t>(have, desc.byteOffset)) +
                         " bytes of samples, but dims and dtype need " + std::to_string(need));
  std::ifstream in(desc.file, std::ios::binary);
  if (!in) throw InputError(desc.file, filePath, "cannot open file");
  in.seekg(std::streamoff(desc.byteOffset));
  return in;
}

}  // namespace

GridField loadRawField(const FieldDesc& desc) {
  const std::string filePath = desc.path + ".file";
  const double count = double(desc.dims[0]) * desc.dims[1] * desc.dims[2];
  checkGridSamples(count, desc.file, desc.path + ".dims");
  const std::size_t bytesPer = sampleBytes(desc.sampleType);
  const std::uintmax_t need = std::uintmax_t(count) * bytesPer;
  std::ifstream in = openSamples(desc, need);

  GridField field;
  field.samples = DenseSamples(int(desc.dims[0]), int(desc.dims[1]), int(desc.dims[2]));
  const bool swap = desc.bigEndian;  // x86-64 is little-endian
  float* out = field.samples.data();
  if (desc.sampleType == SampleType::Float32 && !swap) {
    // Native floats: read straight into the lattice.
    if (!in.read(reinterpret_cast<char*>(out), std::streamsize(need)))
      throw InputError(desc.file, filePath, "file ended early");
  } else {
    std::vector<unsigned char> chunk(bytesPer * desc.dims[0]);
    for (long long row = 0; row < desc.dims[1] * desc.dims[2]; ++row) {
      if (!in.read(reinterpret_cast<char*>(chunk.data()), std::streamsize(chunk.size())))
        throw InputError(desc.file, filePath, "file ended early");
      for (long long i = 0; i < desc.dims[0]; ++i)
        *out++ = decodeSample(desc.sampleType, &chunk[i * bytesPer], swap);
    }
  }
  finishRawField(field, desc);
  return field;
}

GridField loadRawFieldSlices(const FieldDesc& desc, int k0, int k1) {
  const int nz = int(desc.dims[2]);
  k0 = std::clamp(k0, 0, std::max(nz - 2, 0));
  k1 = std::clamp(k1, std::min(k0 + 1, nz - 1), nz - 1);
  if (k0 == 0 && k1 == nz - 1) return loadRawField(desc);
  const std::size_t bytesPer = sampleBytes(desc.sampleType);
  const std::size_t slice = std::size_t(desc.dims[0]) * std::size_t(desc.dims[1]);
  const int depth = k1 - k0 + 1;
  checkGridSamples(double(slice) * depth, desc.file, desc.path + ".dims");
  // The whole file is checked as loadRawField checks it; only the slab's bytes are read.
  std::ifstream in = openSamples(desc, std::uintmax_t(slice) * std::uintmax_t(nz) * bytesPer);
  in.seekg(std::streamoff(desc.byteOffset + std::uintmax_t(k0) * slice * bytesPer));
  GridField field;
  field.samples = DenseSamples(int(desc.dims[0]), int(desc.dims[1]), depth);
  float* out = field.samples.data();
  std::vector<unsigned char> chunk(bytesPer * slice);
  for (int k = 0; k < depth; ++k) {
    if (!in.read(reinterpret_cast<char*>(chunk.data()), std::streamsize(chunk.size())))
      throw InputError(desc.file, desc.path + ".file", "file ended early");
    for (std::size_t i = 0; i < slice; ++i)
      *out++ = decodeSample(desc.sampleType, &chunk[i * bytesPer], desc.bigEndian);
  }
  finishRawField(field, desc);
  // A window of the whole lattice: its map, extent and sample positions are the whole one's.
  field.samples.setFirstIndex({0, 0, k0});
  return field;
}

RawSlabReader::RawSlabReader(const FieldDesc& desc, int depth) : desc_(desc), depth_(depth) {
  bytesPer_ = sampleBytes(desc.sampleType);
  slice_ = std::size_t(desc.dims[0]) * desc.dims[1];
  const std::uintmax_t need = std::uintmax_t(slice_) * desc.dims[2] * bytesPer_;
  in_ = openSamples(desc, need);
}

bool RawSlabReader::next(int& z0, int& n, std::vector<float>& values) {
  if (z_ >= desc_.dims[2]) return false;
  z0 = int(z_);
  n = int(std::min<long long>(depth_, desc_.dims[2] - z_));
  z_ += n;
  const std::size_t count = slice_ * std::size_t(n);
  values.resize(count);
  if (desc_.sampleType == SampleType::Float32 && !desc_.bigEndian) {
    if (!in_.read(reinterpret_cast<char*>(values.data()), std::streamsize(count * 4)))
      throw InputError(desc_.file, desc_.path + ".file", "file ended early");
  } else {
    bytes_.resize(count * bytesPer_);
    if (!in_.read(reinterpret_cast<char*>(bytes_.data()), std::streamsize(bytes_.size())))
      throw InputError(desc_.file, desc_.path + ".file", "file ended early");
    for (std::size_t i = 0; i < count; ++i)
      values[i] = decodeSample(desc_.sampleType, &bytes_[i * bytesPer_], desc_.bigEndian);
  }
  return true;
}

GridField rawFieldFromBytes(const FieldDesc& desc, const unsigned char* bytes, std::size_t size) {
  const std::size_t bytesPer = sampleBytes(desc.sampleType);
  const double count = double(desc.dims[0]) * desc.dims[1] * desc.dims[2];
  checkGridSamples(count, desc.file, desc.path + ".file");
  if (double(size) != count * double(bytesPer))
    throw InputError(desc.file, desc.path + ".file",
                     "data holds " + std::to_string(size) + " bytes, the header needs " +
                         std::to_string(std::uintmax_t(count) * bytesPer));
  GridField field;
  field.samples = DenseSamples(int(desc.dims[0]), int(desc.dims[1]), int(desc.dims[2]));
  float* out = field.samples.data();
  for (std::size_t i = 0; i < field.samples.size(); ++i)
    out[i] = decodeSample(desc.sampleType, bytes + i * bytesPer, desc.bigEndian);
  finishRawField(field, desc);
  return field;
}

void finishRawField(GridField& field, const FieldDesc& desc) {
  normalizeGridSamples(field, desc);
  field.worldFromIndex = Affine::scaleTranslate(desc.spacing, desc.origin);
  field.extentMax = Vec3d(desc.dims[0] - 1, desc.dims[1] - 1, desc.dims[2] - 1);
}

ChargesField makeChargesField(const FieldDesc& desc) {
  ChargesField field;
  for (const PointCharge& c : desc.charges) field.charges.push_back({c.position, c.charge});
  field.boxMin = desc.boxMin;
  field.boxMax = desc.boxMax;
  double lo = INFINITY, hi = -INFINITY;
  constexpr int n = 65;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3d f(i / double(n - 1), j / double(n - 1), k / double(n - 1));
        const Vec3d x = desc.boxMin + (desc.boxMax - desc.boxMin) * f;
        const double v = field.potential(x);
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  field.valueRange = {lo, hi};
  return field;
}

}  // namespace fieldray
