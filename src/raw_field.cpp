#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "fieldray/error.h"
#include "fieldray/field_loaders.h"

namespace fieldray {
namespace {

std::size_t sampleBytes(SampleType t) {
  switch (t) {
    case SampleType::UInt8: return 1;
    case SampleType::Int16:
    case SampleType::UInt16: return 2;
    case SampleType::Int32:
    case SampleType::Float32: return 4;
    case SampleType::Float64: return 8;
  }
  return 1;
}

template <class T>
float decode(const unsigned char* p, bool swap) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return static_cast<float>(v);
}

float decodeSample(SampleType t, const unsigned char* p, bool swap) {
  switch (t) {
    case SampleType::UInt8: return p[0];
    case SampleType::Int16: return decode<std::int16_t>(p, swap);
    case SampleType::UInt16: return decode<std::uint16_t>(p, swap);
    case SampleType::Int32: return decode<std::int32_t>(p, swap);
    case SampleType::Float32: return decode<float>(p, swap);
    case SampleType::Float64: return decode<double>(p, swap);
  }
  return 0;
}

}  // namespace

GridField loadRawField(const FieldDesc& desc) {
  const std::string filePath = desc.path + ".file";
  const double count = double(desc.dims[0]) * desc.dims[1] * desc.dims[2];
  if (count > kMaxGridSamples)
    throw InputError(desc.file, desc.path + ".dims", "grid of " + std::to_string(count) + " samples exceeds the limit");
  const std::size_t bytesPer = sampleBytes(desc.sampleType);
  const std::uintmax_t need = std::uintmax_t(count) * bytesPer;
  std::error_code ec;
  const std::uintmax_t have = std::filesystem::file_size(desc.file, ec);
  if (ec) throw InputError(desc.file, filePath, "cannot open file: " + ec.message());
  // A header (MetaImage .mha) may precede the samples; the samples then run to the end.
  if (have < desc.byteOffset || have - desc.byteOffset != need)
    throw InputError(desc.file, desc.path + ".dims",
                     "file holds " + std::to_string(have - std::min<std::uintmax_t>(have, desc.byteOffset)) +
                         " bytes of samples, but dims and dtype need " + std::to_string(need));
  std::ifstream in(desc.file, std::ios::binary);
  if (!in) throw InputError(desc.file, filePath, "cannot open file");
  in.seekg(std::streamoff(desc.byteOffset));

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
      for (long long i = 0; i < desc.dims[0]; ++i) *out++ = decodeSample(desc.sampleType, &chunk[i * bytesPer], swap);
    }
  }
  finishRawField(field, desc);
  return field;
}

GridField rawFieldFromBytes(const FieldDesc& desc, const unsigned char* bytes, std::size_t size) {
  const std::size_t bytesPer = sampleBytes(desc.sampleType);
  const double count = double(desc.dims[0]) * desc.dims[1] * desc.dims[2];
  if (count > kMaxGridSamples)
    throw InputError(desc.file, desc.path + ".file", "grid of " + std::to_string(count) + " samples exceeds the limit");
  if (double(size) != count * double(bytesPer))
    throw InputError(desc.file, desc.path + ".file", "data holds " + std::to_string(size) + " bytes, the header needs " +
                                                         std::to_string(std::uintmax_t(count) * bytesPer));
  GridField field;
  field.samples = DenseSamples(int(desc.dims[0]), int(desc.dims[1]), int(desc.dims[2]));
  float* out = field.samples.data();
  for (std::size_t i = 0; i < field.samples.size(); ++i) out[i] = decodeSample(desc.sampleType, bytes + i * bytesPer, desc.bigEndian);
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
  if (desc.range) {
    lo = desc.range->lo;
    hi = desc.range->hi;
  }
  field.lo = lo;
  field.invSpan = hi > lo ? 1 / (hi - lo) : 0;
  return field;
}

}  // namespace fieldray
