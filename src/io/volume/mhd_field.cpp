// MetaImage (ITK's `.mhd` with a detached data file, `.mha` with the data after the header):
// `key = value` text lines, then the raw samples, which the raw loader reads; with
// CompressedData = True the samples are one zlib stream (as ITK writes them), inflated into
// memory first, never past the size the header implies. The geometry is ITK's: world =
// Offset + TransformMatrix · (ElementSpacing ∘ index), in LPS millimetres.
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"

namespace fieldray {

MhdData readMhdHeader(const FieldDesc& desc) {
  const std::string path = desc.path + ".file";
  auto fail = [&](const std::string& why) { return InputError(desc.file, path, why); };
  std::ifstream in(desc.file, std::ios::binary);
  if (!in) throw fail("cannot open file");
  std::map<std::string, std::string> header;
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      throw fail("expected \"Key = Value\", got \"" + line.substr(0, 40) + "\"");
    auto trim = [](std::string s) {
      s.erase(0, s.find_first_not_of(" \t\r"));
      s.erase(s.find_last_not_of(" \t\r") + 1);
      return s;
    };
    const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
    header[key] = value;
    if (key == "ElementDataFile") break;  // the last key; LOCAL data starts on the next byte
    if (header.size() > 200) throw fail("header too long");
  }
  auto get = [&](const std::string& key) {
    auto it = header.find(key);
    if (it == header.end()) throw fail("missing " + key);
    return it->second;
  };
  if (get("NDims") != "3")
    throw fail("NDims " + get("NDims") + ": fieldray reads 3D scalar volumes");
  if (header.count("ElementNumberOfChannels") && header["ElementNumberOfChannels"] != "1")
    throw fail("ElementNumberOfChannels must be 1");
  const bool compressed = header.count("CompressedData") && header["CompressedData"] == "True";
  if (header.count("BinaryData") && header["BinaryData"] != "True")
    throw fail("BinaryData = " + header["BinaryData"] + " is not supported (binary data only)");
  FieldDesc raw = desc;
  raw.type = FieldDesc::Type::Raw;
  std::istringstream dims(get("DimSize"));
  for (auto& d : raw.dims)
    if (!(dims >> d) || d < 2) throw fail("DimSize must give three sizes of at least 2");
  if (header.count("ElementSpacing")) {
    std::istringstream s(header["ElementSpacing"]);
    for (int a = 0; a < 3; ++a)
      if (!(s >> raw.spacing[a]) || !(raw.spacing[a] > 0))
        throw fail("ElementSpacing must give three positive numbers");
  }
  // MetaIO spells each of these three ways (metaObject.cxx); ITK writes the first.
  auto firstKey = [&](std::initializer_list<const char*> names) -> std::string {
    for (const char* name : names)
      if (header.count(name)) return name;
    return "";
  };
  auto numbers = [&](const std::string& key, double* out, int n) {
    std::istringstream s(header[key]);
    for (int i = 0; i < n; ++i)
      if (!(s >> out[i]) || !std::isfinite(out[i]))
        throw fail(key + " must give " + std::to_string(n) + " finite numbers");
    std::string rest;
    if (s >> rest) throw fail(key + " gives more than " + std::to_string(n) + " numbers");
  };
  const std::string offsetKey = firstKey({"Offset", "Origin", "Position"});
  if (!offsetKey.empty()) numbers(offsetKey, &raw.origin[0], 3);
  // The world of a MetaImage is ITK's physical space, LPS millimetres. TransformMatrix holds
  // the index axes' directions, axis after axis: its first three numbers are where i points
  // (ITK's MetaImageIO reads it so). CenterOfRotation belongs to transforms, not to images:
  // ITK ignores it for an image, and so does fieldray.
  MhdData out;
  const std::string matrixKey = firstKey({"TransformMatrix", "Rotation", "Orientation"});
  Mat3d direction = Mat3d::identity();
  if (!matrixKey.empty()) {
    double m[9];
    numbers(matrixKey, m, 9);
    for (int axis = 0; axis < 3; ++axis)
      for (int r = 0; r < 3; ++r) direction(r, axis) = m[3 * axis + r];
    out.frame = WorldFrame::LPS;
  } else if (header.count("AnatomicalOrientation")) {
    // Without a matrix, the three letters name where each axis comes from, ITK's way: "RAI"
    // (what ITK writes for the identity) is i from right to left, j from anterior to
    // posterior, k from inferior to superior.
    const std::string code = header["AnatomicalOrientation"];
    if (code.size() == 3 && code != "???") {
      const std::string from = "RLAPIS";
      bool used[3] = {false, false, false};
      direction = Mat3d::zero();
      for (int axis = 0; axis < 3; ++axis) {
        const auto letter = from.find(char(std::toupper(static_cast<unsigned char>(code[axis]))));
        if (letter == std::string::npos || used[letter / 2])
          throw fail("AnatomicalOrientation \"" + code +
                     "\" must name each of R/L, A/P, I/S once (e.g. RAI)");
        used[letter / 2] = true;
        direction(int(letter / 2), axis) = letter % 2 == 0 ? 1.0 : -1.0;
      }
      out.frame = WorldFrame::LPS;
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    Vec3d column(direction(0, axis), direction(1, axis), direction(2, axis));
    if (!(column.length() > 0))
      throw fail(matrixKey + ": axis " + std::to_string(axis) + " is zero");
    column /= column.length();  // ITK's directions are unit; spacing carries the length
    for (int r = 0; r < 3; ++r) out.worldFromIndex.linear(r, axis) = column[r] * raw.spacing[axis];
  }
  out.worldFromIndex.offset = raw.origin;
  const double det = out.worldFromIndex.linear.det();
  if (!(std::abs(det) > 1e-12 * raw.spacing[0] * raw.spacing[1] * raw.spacing[2]))
    throw fail(matrixKey + " is singular: two index axes point the same way");
  out.axisAligned = direction == Mat3d::identity();
  const std::map<std::string, SampleType> types = {
      {"MET_UCHAR", SampleType::UInt8},   {"MET_SHORT", SampleType::Int16},
      {"MET_USHORT", SampleType::UInt16}, {"MET_INT", SampleType::Int32},
      {"MET_FLOAT", SampleType::Float32}, {"MET_DOUBLE", SampleType::Float64}};
  const auto type = types.find(get("ElementType"));
  if (type == types.end()) throw fail("unsupported ElementType " + get("ElementType"));
  raw.sampleType = type->second;
  const std::string order = header.count("BinaryDataByteOrderMSB")
                                ? header["BinaryDataByteOrderMSB"]
                            : header.count("ElementByteOrderMSB") ? header["ElementByteOrderMSB"]
                                                                  : "False";
  raw.bigEndian = order == "True";
  const std::string data = get("ElementDataFile");
  if (data.empty()) throw fail("ElementDataFile is empty (a file name or LOCAL)");
  if (data == "LIST")
    throw fail("ElementDataFile \"" + data +
               "\": slice lists are not supported (one file or LOCAL)");
  if (data == "LOCAL") {
    raw.byteOffset = std::uintmax_t(in.tellg());
  } else {
    if (data.find('\0') != std::string::npos) throw fail("ElementDataFile contains a NUL byte");
    const std::filesystem::path p(data);
    raw.file = (p.is_absolute() ? p : std::filesystem::path(desc.file).parent_path() / p).string();
    // A folder opens as a stream and throws on its first read (found by fuzzing).
    std::error_code ec;
    const auto type = std::filesystem::status(raw.file, ec).type();
    if (type == std::filesystem::file_type::directory)
      throw fail("ElementDataFile \"" + data + "\" is a directory");
    if (!ec && type != std::filesystem::file_type::regular &&
        type != std::filesystem::file_type::not_found)
      throw fail("ElementDataFile \"" + data + "\" is not a regular file");
  }
  out.raw = raw;
  out.compressed = compressed;
  return out;
}

namespace {

/// The samples of a CompressedData = True MetaImage (`raw` its header's raw description).
GridField inflateMhdSamples(const FieldDesc& desc, const FieldDesc& raw) {
  const std::string path = desc.path + ".file";
  auto fail = [&](const std::string& why) { return InputError(desc.file, path, why); };

  // Samples, not bytes, against the grid limit (a uint8 volume holds 8× the samples of its
  // float-sized byte count), before anything is read or allocated.
  const double samples = double(raw.dims[0]) * raw.dims[1] * raw.dims[2];
  checkGridSamples(samples, desc.file, path);
  // The compressed stream: the rest of the .mha, or the whole data file.
  std::ifstream src(raw.file, std::ios::binary);
  if (!src) throw InputError(raw.file, path, "cannot open file");
  src.seekg(std::streamoff(raw.byteOffset));
  const std::string packed((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
  const std::size_t bytesPer =
      raw.sampleType == SampleType::UInt8                                           ? 1
      : raw.sampleType == SampleType::Int16 || raw.sampleType == SampleType::UInt16 ? 2
      : raw.sampleType == SampleType::Float64                                       ? 8
                                                                                    : 4;
  const double need = samples * double(bytesPer);
  // zlib cannot expand data more than about 1032 times.
  if (need > 1032.0 * double(packed.size()) + 1024)
    throw fail("the compressed data (" + std::to_string(packed.size()) + " bytes) cannot hold " +
               std::to_string(std::uintmax_t(need)) + " bytes of samples");
  std::vector<unsigned char> bytes(static_cast<std::size_t>(need));
  z_stream z{};
  if (inflateInit2(&z, 15 + 32) != Z_OK)
    throw fail("zlib initialisation failed");  // zlib or gzip header
  // zlib counts in 32-bit uInt: feed and drain in chunks of at most 1 GiB, so streams past
  // 4 GiB are neither truncated nor wrapped.
  constexpr std::size_t kChunk = std::size_t(1) << 30;
  std::size_t fed = 0, given = 0;
  int status = Z_OK;
  for (;;) {
    if (z.avail_in == 0 && fed < packed.size()) {
      const std::size_t n = std::min(kChunk, packed.size() - fed);
      z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(packed.data() + fed));
      z.avail_in = uInt(n);
      fed += n;
    }
    if (z.avail_out == 0 && given < bytes.size()) {
      const std::size_t n = std::min(kChunk, bytes.size() - given);
      z.next_out = bytes.data() + given;
      z.avail_out = uInt(n);
      given += n;
    }
    status = inflate(&z, Z_NO_FLUSH);
    if (status == Z_STREAM_END) break;
    const bool moreIn = z.avail_in == 0 && fed < packed.size();
    const bool moreOut = z.avail_out == 0 && given < bytes.size();
    if (status == Z_OK || (status == Z_BUF_ERROR && (moreIn || moreOut))) continue;
    break;  // corrupt data, or no input or room left
  }
  const std::size_t produced = std::size_t(z.total_out);
  inflateEnd(&z);
  if (status != Z_STREAM_END)
    throw fail(produced == bytes.size()
                   ? "the compressed data holds more than DimSize × ElementType"
                   : "the compressed data is truncated or corrupt (inflated " +
                         std::to_string(produced) + " of " + std::to_string(bytes.size()) +
                         " bytes)");
  return rawFieldFromBytes(raw, bytes.data(), bytes.size());
}

}  // namespace

GridField loadMhdField(const FieldDesc& desc) {
  const MhdData mhd = readMhdHeader(desc);
  GridField field = mhd.compressed ? inflateMhdSamples(desc, mhd.raw) : loadRawField(mhd.raw);
  field.worldFromIndex = mhd.worldFromIndex;
  field.info.frame = mhd.frame;
  return field;
}

}  // namespace fieldray
