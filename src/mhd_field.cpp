// MetaImage (ITK's `.mhd` with a detached data file, `.mha` with the data after the header):
// `key = value` text lines, then the raw samples, which the raw loader reads.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "fieldray/error.h"
#include "fieldray/field_loaders.h"

namespace fieldray {

GridField loadMhdField(const FieldDesc& desc) {
  const std::string path = desc.path + ".file";
  auto fail = [&](const std::string& why) { return InputError(desc.file, path, why); };
  std::ifstream in(desc.file, std::ios::binary);
  if (!in) throw fail("cannot open file");
  std::map<std::string, std::string> header;
  std::string line;
  while (std::getline(in, line)) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw fail("expected \"Key = Value\", got \"" + line.substr(0, 40) + "\"");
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
  if (get("NDims") != "3") throw fail("NDims " + get("NDims") + ": fieldray reads 3D scalar volumes");
  if (header.count("ElementNumberOfChannels") && header["ElementNumberOfChannels"] != "1")
    throw fail("ElementNumberOfChannels must be 1");
  if (header.count("CompressedData") && header["CompressedData"] == "True")
    throw fail("CompressedData = True is not supported (uncompressed data only)");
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
      if (!(s >> raw.spacing[a]) || !(raw.spacing[a] > 0)) throw fail("ElementSpacing must give three positive numbers");
  }
  const std::string offsetKey = header.count("Offset") ? "Offset" : header.count("Origin") ? "Origin" : "";
  if (!offsetKey.empty()) {
    std::istringstream s(header[offsetKey]);
    for (int a = 0; a < 3; ++a)
      if (!(s >> raw.origin[a])) throw fail(offsetKey + " must give three numbers");
  }
  const std::map<std::string, SampleType> types = {
      {"MET_UCHAR", SampleType::UInt8},  {"MET_SHORT", SampleType::Int16},   {"MET_USHORT", SampleType::UInt16},
      {"MET_INT", SampleType::Int32},    {"MET_FLOAT", SampleType::Float32}, {"MET_DOUBLE", SampleType::Float64}};
  const auto type = types.find(get("ElementType"));
  if (type == types.end()) throw fail("unsupported ElementType " + get("ElementType"));
  raw.sampleType = type->second;
  const std::string order = header.count("BinaryDataByteOrderMSB") ? header["BinaryDataByteOrderMSB"]
                            : header.count("ElementByteOrderMSB") ? header["ElementByteOrderMSB"] : "False";
  raw.bigEndian = order == "True";
  const std::string data = get("ElementDataFile");
  if (data == "LOCAL") {
    raw.byteOffset = std::uintmax_t(in.tellg());
  } else {
    const std::filesystem::path p(data);
    raw.file = (p.is_absolute() ? p : std::filesystem::path(desc.file).parent_path() / p).string();
  }
  return loadRawField(raw);
}

}  // namespace fieldray
