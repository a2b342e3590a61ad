#include "vtk_xml.h"

#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "fieldray/io/tuple_magnitude.h"
#include "fieldray/util/error.h"

namespace fieldray::vtk_xml {
namespace {

std::size_t typeSize(const std::string& t) {
  if (t == "Int8" || t == "UInt8") return 1;
  if (t == "Int16" || t == "UInt16") return 2;
  if (t == "Int32" || t == "UInt32" || t == "Float32") return 4;
  if (t == "Int64" || t == "UInt64" || t == "Float64") return 8;
  return 0;
}

double decode(const std::string& t, const unsigned char* p, bool swap) {
  unsigned char b[8];
  const std::size_t n = typeSize(t);
  if (swap)
    std::reverse_copy(p, p + n, b);
  else
    std::copy(p, p + n, b);
  auto as = [&](auto v) {
    std::memcpy(&v, b, sizeof v);
    return double(v);
  };
  if (t == "Int8") return as(std::int8_t());
  if (t == "UInt8") return as(std::uint8_t());
  if (t == "Int16") return as(std::int16_t());
  if (t == "UInt16") return as(std::uint16_t());
  if (t == "Int32") return as(std::int32_t());
  if (t == "UInt32") return as(std::uint32_t());
  if (t == "Int64") return as(std::int64_t());
  if (t == "UInt64") return as(std::uint64_t());
  if (t == "Float32") return as(float());
  return as(double());
}

int base64Digit(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

/// Bytes of a payload on demand: raw bytes, or base64 decoded one 4-character quantum at a
/// time (so header and data may be separately padded streams).
class ByteSource {
 public:
  ByteSource(const char* begin, const char* end, bool base64)
      : p_(begin), end_(end), base64_(base64) {}

  /// Makes bytes() hold at least n bytes; false if the payload ends first.
  bool require(std::size_t n) {
    while (bytes_.size() < n) {
      if (!base64_) {
        const std::size_t want = std::min<std::size_t>(n - bytes_.size(), std::size_t(end_ - p_));
        if (want == 0) return false;
        bytes_.insert(bytes_.end(), p_, p_ + want);
        p_ += want;
        continue;
      }
      int digits[4], k = 0, pad = 0;
      while (k < 4 && p_ < end_) {
        const char c = *p_++;
        if (c == '=') {
          digits[k++] = 0;
          ++pad;
        } else if (const int d = base64Digit(c); d >= 0) {
          digits[k++] = d;
        } else if (!std::isspace(static_cast<unsigned char>(c))) {
          return false;
        }
      }
      if (k < 4) return false;
      const std::uint32_t v = (digits[0] << 18) | (digits[1] << 12) | (digits[2] << 6) | digits[3];
      const unsigned char out[3] = {static_cast<unsigned char>(v >> 16),
                                    static_cast<unsigned char>(v >> 8),
                                    static_cast<unsigned char>(v)};
      bytes_.insert(bytes_.end(), out, out + 3 - std::min(pad, 2));
    }
    return true;
  }
  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  const char* p_;
  const char* end_;
  bool base64_;
  std::vector<unsigned char> bytes_;
};

}  // namespace

Document::Document(const std::string& file, const std::string& jsonPath,
                   const std::string& expectedType)
    : file_(file), path_(jsonPath) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail("cannot open file");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Raw appended bytes are not XML: cut them out before parsing.
  const auto tag = text.find("<AppendedData");
  if (tag != std::string::npos) {
    const auto open = text.find('>', tag), close = text.rfind("</AppendedData>");
    const auto mark = open == std::string::npos ? open : text.find('_', open);
    if (open == std::string::npos || close == std::string::npos || mark == std::string::npos ||
        mark > close)
      fail("malformed <AppendedData> block");
    const std::string head = text.substr(tag, open - tag);
    appendedBase64_ = head.find("encoding=\"base64\"") != std::string::npos;
    appended_ = text.substr(mark + 1, close - mark - 1);
    text.erase(open + 1, close - open - 1);
  }
  const pugi::xml_parse_result ok = doc_.load_buffer(text.data(), text.size());
  if (!ok)
    fail(std::string("XML error at byte ") + std::to_string(ok.offset) + ": " + ok.description());
  const pugi::xml_node root = doc_.child("VTKFile");
  if (!root) fail("no <VTKFile> element");
  const std::string type = root.attribute("type").as_string();
  if (type != expectedType) fail("VTKFile type \"" + type + "\" is not " + expectedType);
  bigEndian_ = std::string(root.attribute("byte_order").as_string("LittleEndian")) == "BigEndian";
  const std::string header = root.attribute("header_type").as_string("UInt32");
  if (header != "UInt32" && header != "UInt64") fail("unsupported header_type \"" + header + "\"");
  header64_ = header == "UInt64";
  const std::string compressor = root.attribute("compressor").as_string("");
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
    fail("unsupported compressor \"" + compressor + "\" (only vtkZLibDataCompressor)");
  zlib_ = !compressor.empty();
  dataset_ = root.child(expectedType.c_str());
  if (!dataset_) fail("no <" + expectedType + "> element");
}

void Document::fail(const std::string& why) const { throw InputError(file_, path_, why); }

std::vector<unsigned char> Document::payload(const pugi::xml_node& array,
                                             const std::string& name) const {
  const std::string format = array.attribute("format").as_string("ascii");
  const char *begin, *end;
  bool base64;
  std::string inlineText;
  if (format == "binary") {
    inlineText = array.text().get();
    begin = inlineText.data();
    end = begin + inlineText.size();
    base64 = true;
  } else {
    const long long offset = array.attribute("offset").as_llong(-1);
    if (offset < 0 || std::size_t(offset) > appended_.size())
      fail("DataArray \"" + name + "\" has no valid appended offset");
    begin = appended_.data() + offset;
    end = appended_.data() + appended_.size();
    base64 = appendedBase64_;
  }
  ByteSource src(begin, end, base64);
  const std::size_t word = header64_ ? 8 : 4;
  auto headerWord = [&](std::size_t i) {
    if (!src.require((i + 1) * word))
      fail("DataArray \"" + name + "\": payload ends in its header");
    return std::uint64_t(
        decode(header64_ ? "UInt64" : "UInt32", &src.bytes()[i * word], bigEndian_));
  };
  if (!zlib_) {
    const std::uint64_t n = headerWord(0);
    if (n > std::uint64_t(end - begin))
      fail("DataArray \"" + name + "\": header claims more bytes than the file holds");
    if (!src.require(word + n)) fail("DataArray \"" + name + "\": payload truncated");
    return std::vector<unsigned char>(src.bytes().begin() + word, src.bytes().begin() + word + n);
  }
  const std::uint64_t blocks = headerWord(0), blockSize = headerWord(1), lastSize = headerWord(2);
  if (blocks > std::uint64_t(end - begin))
    fail("DataArray \"" + name + "\": malformed compression header");
  std::vector<std::uint64_t> sizes(blocks);
  std::uint64_t compressed = 0;
  const std::uint64_t available = std::uint64_t(end - begin);
  for (std::uint64_t b = 0; b < blocks; ++b) {
    sizes[b] = headerWord(3 + b);
    // Checked one by one, so the sum cannot wrap past the bound.
    if (sizes[b] > available || (compressed += sizes[b]) > available)
      fail("DataArray \"" + name + "\": compressed payload truncated");
  }
  if (blockSize > 1100 * (available + 64) || lastSize > blockSize)
    fail("DataArray \"" + name + "\": malformed compression header");
  const std::size_t head = (3 + blocks) * word;
  if (compressed > std::uint64_t(end - begin) || !src.require(head + compressed))
    fail("DataArray \"" + name + "\": compressed payload truncated");
  const std::uint64_t total =
      blocks == 0 ? 0 : (blocks - 1) * blockSize + (lastSize ? lastSize : blockSize);
  // zlib's best ratio is about 1032:1; a header claiming more is lying.
  if (total > 1100 * (compressed + 64))
    fail("DataArray \"" + name + "\": malformed compression header");
  std::vector<unsigned char> out(total);
  std::size_t at = head, written = 0;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    uLongf size = uLongf(b + 1 == blocks && lastSize ? lastSize : blockSize);
    const uLongf expected = size;
    if (uncompress(out.data() + written, &size, &src.bytes()[at], uLong(sizes[b])) != Z_OK ||
        size != expected)
      fail("DataArray \"" + name + "\": zlib block " + std::to_string(b) + " does not decompress");
    at += sizes[b];
    written += size;
  }
  return out;
}

std::vector<double> Document::values(const pugi::xml_node& array, std::size_t tuples,
                                     bool allComponents) const {
  const std::string name = array.attribute("Name").as_string("(unnamed)");
  const std::string type = array.attribute("type").as_string();
  const std::size_t bytes = typeSize(type);
  if (bytes == 0) fail("DataArray \"" + name + "\" has unsupported type \"" + type + "\"");
  const int components = array.attribute("NumberOfComponents").as_int(1);
  if (components < 1 || components > 9)
    fail("DataArray \"" + name + "\" has " + std::to_string(components) + " components");
  // No array can hold more values than the file has bytes: this also keeps the products below
  // from wrapping (a NumberOfPoints near 2^64 once read past the buffer).
  if (tuples > std::size_t(1) << 40)
    fail("DataArray \"" + name + "\": " + std::to_string(tuples) + " tuples is impossible");
  const std::size_t count = tuples * std::size_t(components);
  std::vector<double> all;
  const std::string format = array.attribute("format").as_string("ascii");
  if (format == "ascii") {
    const char* text = array.text().get();
    if (std::strlen(text) / 2 + 1 < count)
      fail("DataArray \"" + name + "\" holds fewer than " + std::to_string(count) + " values");
    std::istringstream in(text);
    all.resize(count);
    for (double& v : all)
      if (!(in >> v))
        fail("DataArray \"" + name + "\" holds fewer than " + std::to_string(count) + " numbers");
  } else if (format == "binary" || format == "appended") {
    const auto raw = payload(array, name);
    if (raw.size() != count * bytes)
      fail("DataArray \"" + name + "\" holds " + std::to_string(raw.size()) + " bytes, expected " +
           std::to_string(count * bytes));
    all.resize(count);
    for (std::size_t i = 0; i < count; ++i) all[i] = decode(type, &raw[i * bytes], bigEndian_);
  } else {
    fail("DataArray \"" + name + "\" has unknown format \"" + format + "\"");
  }
  return allComponents ? all : tupleMagnitudes(std::move(all), components);
}

pugi::xml_node findArray(const pugi::xml_node& parent, const std::string& name) {
  for (pugi::xml_node a : parent.children("DataArray"))
    if (name.empty() || name == a.attribute("Name").as_string()) return a;
  return {};
}

}  // namespace fieldray::vtk_xml
