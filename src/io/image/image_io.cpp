#include "fieldray/io/image/image_io.h"

#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "fieldray/io/formats.h"
#include "fieldray/io/image/exr_file.h"
#include "fieldray/io/image/image_codec.h"
#include "fieldray/io/image/png_file.h"
#include "fieldray/util/error.h"
#include "fieldray/util/memory_budget.h"
#include "fieldray/util/temp_files.h"

namespace fieldray {
namespace fs = std::filesystem;

/// The largest property image `color` and Python read (64 Mi pixels, 2.5 GB as float32 ×10).
constexpr std::size_t kMaxPropertyImagePixels = 64u * 1024 * 1024;
namespace {

/// A library's message as one line (OpenImageIO's may hold several): the error contract.
std::string oneLine(std::string message) {
  while (!message.empty() && message.back() == '\n') message.pop_back();
  for (char& c : message)
    if (c == '\n') c = ' ';
  return message;
}

}  // namespace

bool isPropertyFormat(const std::string& path) { return lowerExtension(path) == ".exr"; }

bool isOutputFormat(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".exr" || ext == ".png" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" ||
         ext == ".jpeg";
}

void checkOutputPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (!isOutputFormat(path))
    throw InputError(path, "",
                     "unsupported output format \"" + ext + "\" (use .exr, .png, .tif or .jpg)");
  const fs::path folder = fs::path(path).parent_path();
  if (!folder.empty() && !fs::is_directory(folder))
    throw InputError(path, "", "output folder \"" + folder.string() + "\" does not exist");
  if (fs::is_directory(path)) throw InputError(path, "", "output is a folder");
  if (::access(folder.empty() ? "." : folder.c_str(), W_OK) != 0)
    throw InputError(path, "", "the output folder is not writable");
}

std::vector<NamedChannel> propertyChannels(const PropertyImage& image) {
  std::vector<NamedChannel> out;
  const auto properties = image.properties();
  for (std::size_t c = 0; c < kPropertyCount; ++c) out.push_back({kPropertyChannels[c], properties[c]});
  if (image.hasSurfaces()) {
    const auto surfaces = image.surfaces();
    for (std::size_t c = 0; c < surfaces.size(); ++c) out.push_back({kSurfaceChannels[c], surfaces[c]});
  }
  for (const AttributeChannels& a : image.attributes) {
    out.push_back({attributeChannel(a.name, false), &a.peak});
    out.push_back({attributeChannel(a.name, true), &a.mean});
  }
  return out;
}

std::string outputTarget(const std::string& path) {
  std::error_code ec;
  fs::path target = fs::weakly_canonical(fs::path(path), ec);
  if (ec) target = fs::path(path);
  if (fs::exists(target, ec) && !fs::is_regular_file(target, ec))
    throw InputError(path, "", "the output exists and is not a regular file");
  return target.string();
}

std::vector<unsigned char> toEightBit(const std::vector<float>& rgb) {
  std::vector<unsigned char> bytes(rgb.size());
  for (std::size_t i = 0; i < rgb.size(); ++i)
    bytes[i] = static_cast<unsigned char>(std::lround(std::clamp(rgb[i], 0.0f, 1.0f) * 255));
  return bytes;
}

std::vector<unsigned char> encodePng(int w, int h, const std::vector<float>& rgb) {
  std::vector<unsigned char> file;
  const std::string error = encodePngFile(w, h, toEightBit(rgb).data(), {}, file);
  if (!error.empty()) throw std::runtime_error(error);
  return file;
}

namespace {

/// Writes encoded bytes to `temp` and reads them back: a write that failed silently (a full
/// disk, a file-size limit) is caught here rather than renamed into place.
void writeBytesVerified(const fs::path& temp, const std::string& path,
                        const std::vector<unsigned char>& bytes) {
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.close();
    if (!out) throw InputError(path, "", "cannot write image (disk full or a file-size limit?)");
  }
  std::ifstream in(temp, std::ios::binary);
  std::vector<unsigned char> back(bytes.size() + 1);
  in.read(reinterpret_cast<char*>(back.data()), std::streamsize(back.size()));
  if (std::size_t(in.gcount()) != bytes.size() ||
      !std::equal(bytes.begin(), bytes.end(), back.begin()))
    throw InputError(path, "",
                     "the image did not read back whole (disk full or a file-size limit?)");
}

}  // namespace

void writeImage(const std::string& path, int w, int h, const std::vector<float>& rgb,
                const std::vector<NamedChannel>& extra, const ImageMetadata& metadata) {
  writeImages({path}, w, h, rgb, extra, metadata);
}

void writeImages(const std::vector<std::string>& paths, int w, int h, const std::vector<float>& rgb,
                 const std::vector<NamedChannel>& extra, const ImageMetadata& metadata) {
  struct Staged {
    fs::path temp, target;
  };
  std::vector<Staged> staged;
  std::vector<std::unique_ptr<TemporaryFileGuard>> guards;  // until every rename is done
  auto removeTemps = [&] {
    std::error_code ec;
    for (const Staged& s : staged) fs::remove(s.temp, ec);
  };
  try {
    for (const std::string& path : paths) {
      checkOutputPath(path);
      const fs::path target = outputTarget(path);
      staged.push_back({target.parent_path() / ("." + target.filename().string() + ".tmp" +
                                                std::to_string(::getpid())),
                        target});
      guards.push_back(std::make_unique<TemporaryFileGuard>(staged.back().temp.string()));
      const bool exr = isPropertyFormat(path);
      // A legend belongs to the colour image only (docs/design.md §3): an 8-bit output gets its
      // rows below the data, counted in its metadata; a property image keeps the camera's size.
      const int rows = exr ? h : int(rgb.size() / (3 * std::size_t(w)));
      if (exr) {  // OpenEXR in the core: no image module to open (exr_file.h)
        ExrLayout layout{w, rows, {}, metadata, {}};
        const char* rgbNames[3] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c) layout.channels.push_back({rgbNames[c], rgb.data() + c, 3});
        for (const NamedChannel& c : extra)
          layout.channels.push_back({c.name, c.values->data(), 1});
        // As many compression threads as the render may use (--threads caps both).
        const int threads =
            int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
        std::uint64_t bytes = 0;
        const std::string error = writeExrFile(layout, threads, staged.back().temp.string(), bytes);
        if (!error.empty()) throw InputError(path, "", oneLine(error));
        std::error_code ec;
        if (fs::file_size(staged.back().temp, ec) != bytes || ec)  // as writeBytesVerified
          throw InputError(path, "",
                           "the image did not read back whole (disk full or a file-size limit?)");
        continue;
      }
      CodecImage image;
      image.width = w;
      image.height = rows;
      image.channels = 3;
      image.eightBit = true;
      if (rows > h) image.ints.emplace_back(kLegendRowsKey, rows - h);
      image.strings = metadata;
      const std::vector<unsigned char> bytes = toEightBit(rgb);
      if (lowerExtension(path) == ".png") {  // libpng in the core: no image module to open
        std::vector<unsigned char> file;
        std::vector<std::pair<std::string, std::string>> text = metadata;
        for (const auto& [key, value] : image.ints) text.emplace_back(key, std::to_string(value));
        const std::string error = encodePngFile(w, rows, bytes.data(), text, file);
        if (!error.empty()) throw InputError(path, "", error);
        writeBytesVerified(staged.back().temp, path, file);
        continue;
      }
      const std::string error =
          imageCodec().writeVerified(staged.back().temp.string(), path, image, bytes.data());
      if (!error.empty()) throw InputError(path, "", oneLine(error));
    }
  } catch (...) {
    removeTemps();  // all or nothing: no output replaced
    throw;
  }
  for (std::size_t i = 0; i < staged.size(); ++i) {
    std::error_code ec;
    fs::rename(staged[i].temp, staged[i].target, ec);
    if (ec) {
      for (std::size_t j = i; j < staged.size(); ++j) fs::remove(staged[j].temp, ec);
      throw InputError(staged[i].target.string(), "",
                       "cannot move the finished image into place: " + ec.message());
    }
  }
}

namespace {

/// The attributes of an OpenEXR header against the file, before OpenImageIO reads it: OpenEXR
/// allocates each attribute's value by its claimed size (a 2.8 kB file claiming a 1.9 GB string
/// took 2.3 GB, found by fuzzing) and its line-offset table by the data window's height.
/// Written by hand: neither library offers a validating header read. Layout (OpenEXR file
/// format): magic, version, then (name\0 type\0 int32 size, value)… ending in an empty name;
/// a multi-part file repeats headers until an empty one. Deep data is refused: OpenEXR would
/// flatten it, with per-pixel sample counts taken from the file.
void checkExrHeader(const std::string& path, std::size_t maxPixels) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const std::size_t fileSize = fs::file_size(path, ec);
  auto fail = [&](const std::string& why) {
    throw InputError(path, "", "not a valid EXR file: " + why);
  };
  // Only the bytes the walk looks at are read: the header, not the pixels after it.
  auto readAt = [&](std::size_t offset, std::size_t count) {
    std::string out(offset < fileSize ? std::min(count, fileSize - offset) : 0, '\0');
    in.clear();
    in.seekg(std::streamoff(offset));
    in.read(out.data(), std::streamsize(out.size()));
    out.resize(std::size_t(in.gcount()));
    return out;
  };
  if (ec) throw InputError(path, "", fs::exists(path) ? "cannot read the file" : "no such file");
  if (fileSize < 8) fail("shorter than its header");
  const std::string start = readAt(0, 8);
  std::int32_t magic = 0, version = 0;
  if (start.size() < 8) fail("shorter than its header");
  std::memcpy(&magic, start.data(), 4);
  std::memcpy(&version, start.data() + 4, 4);
  if (magic != 20000630) return;  // not OpenEXR: OpenImageIO says what it is
  if (version & 0x800) fail("deep data (fieldray writes flat images only)");
  const bool multipart = version & 0x1000;
  std::size_t at = 8;
  auto text = [&](const char* what) {
    const std::string window = readAt(at, 256);  // a name of at most 255 characters, and \0
    const std::size_t end = window.find('\0');
    if (end == std::string::npos) fail(std::string("an unterminated ") + what);
    at += end + 1;
    return window.substr(0, end);
  };
  for (int part = 0;; ++part) {
    bool any = false, sawChannels = false, sawWindow = false;
    double pixels = 0, channels = 0;
    for (;;) {
      const std::string name = text("attribute name");
      if (name.empty()) break;
      any = true;
      const std::string type = text("attribute type");
      std::int32_t size = 0;
      const std::string sizeBytes = readAt(at, 4);
      if (sizeBytes.size() < 4) fail("the file ends inside attribute \"" + name + "\"");
      std::memcpy(&size, sizeBytes.data(), 4);
      at += 4;
      if (size < 0 || std::size_t(size) > fileSize - at)
        fail("attribute \"" + name + "\" claims " + std::to_string(size) +
             " bytes, more than the file holds");
      // The attributes that size OpenEXR's buffers must have their own type and size: one of
      // another shape would be skipped here and read by OpenEXR all the same.
      const bool box = name == "dataWindow" || name == "displayWindow";
      if ((box && (type != "box2i" || size != 16)) || (name == "channels" && type != "chlist") ||
          (name == "tiles" && (type != "tiledesc" || size != 9)))
        fail("attribute \"" + name + "\" of type \"" + type + "\" and " + std::to_string(size) +
             " bytes");
      if (name == "type" && type == "string" &&
          readAt(at, std::size_t(size)).rfind("deep", 0) == 0)
        fail("deep data (fieldray writes flat images only)");
      if (name == "channels" && type == "chlist") {
        // Each: name\0, int32 pixel type, uint8 linear, 3 reserved, int32 x and y sampling;
        // then \0. OpenEXR sizes its line buffers from these unchecked (a 371-byte file with
        // a garbled list took 1.8 GB, found by fuzzing); fieldray writes sampling 1 only.
        const std::string list = readAt(at, std::size_t(size));
        std::size_t c = 0;
        for (channels = 0;; ++channels) {
          const std::size_t zero = list.find('\0', c);
          if (zero == std::string::npos || channels > 64) fail("a damaged channel list");
          if (zero == c) break;
          if (list.size() - (zero + 1) < 16) fail("a damaged channel list");
          std::int32_t fields[4];  // pixel type, linear + reserved, x sampling, y sampling
          std::memcpy(fields, list.data() + zero + 1, 16);
          if (fields[0] < 0 || fields[0] > 2 || fields[2] != 1 || fields[3] != 1)
            fail("channel \"" + list.substr(c, zero - c) +
                 "\" has a type or sampling fieldray does not write");
          c = zero + 17;
        }
        sawChannels = true;
      }
      if (name == "dataWindow" && type == "box2i" && size == 16) {
        sawWindow = true;
        std::int32_t box[4];
        std::memcpy(box, readAt(at, 16).data(), 16);  // size 16, within the file (above)
        const double w = double(box[2]) - box[0] + 1, h = double(box[3]) - box[1] + 1;
        pixels = w * h;
        if (!(w >= 1 && h >= 1 && w * h <= double(maxPixels)))
          fail("a data window of " + std::to_string(std::int64_t(w)) + " x " +
               std::to_string(std::int64_t(h)) + " pixels");
      }
      at += std::size_t(size);
    }
    if (any && !(sawChannels && sawWindow)) fail("a header without channels or data window");
    // The reader holds the file's pixels (at most 4 bytes a channel), their float copy and the
    // split property channels at once.
    if (any) checkMemoryBudget(3 * 4 * pixels * channels, "reading the image's pixels", path, "");
    if (!multipart || !any) break;
    if (part > 1000) fail("too many parts");
  }
}

}  // namespace

PropertyImage readPropertyImage(const std::string& path, ImageMetadata& metadata) {
  checkExrHeader(path, kMaxPropertyImagePixels);
  // An EXR through the core's OpenEXR (exr_file.h), opened once: its header first, then only
  // the channels kept, each straight into its plane. Another format through OpenImageIO,
  // which reads it whole and interleaved, and says what it is.
  ExrReader reader;
  const bool exr = reader.isExr(path);
  CodecImage spec;
  std::vector<float> pixels;  // OpenImageIO's
  if (exr) {
    if (const std::string error = reader.open(path, kMaxPropertyImagePixels); !error.empty())
      throw InputError(path, "", oneLine(error));
    ExrImage header = reader.header();
    spec.width = header.width, spec.height = header.height;
    spec.channels = int(header.channelNames.size());
    spec.channelNames = std::move(header.channelNames);
    spec.strings = std::move(header.strings);
    spec.ints = std::move(header.ints);
  } else if (const std::string error =
                 imageCodec().read(path, kMaxPropertyImagePixels, spec, pixels);
             !error.empty()) {
    throw InputError(path, "", oneLine(error));
  }
  auto channelIndex = [&](const std::string& name) {
    const auto it = std::find(spec.channelNames.begin(), spec.channelNames.end(), name);
    return it == spec.channelNames.end() ? -1 : int(it - spec.channelNames.begin());
  };
  for (const char* name : kPropertyChannels)
    if (channelIndex(name) < 0)
      throw InputError(path, "", std::string("not a property image: no channel ") + name);
  int legendRows = 0;
  for (const auto& [key, value] : spec.ints)
    if (key == kLegendRowsKey) legendRows = value;
  if (legendRows < 0 || legendRows >= spec.height)
    throw InputError(path, "", std::string(kLegendRowsKey) + " out of range");
  PropertyImage image(spec.width, spec.height - legendRows);  // the legend's rows hold no data
  // Where each kept channel goes: its name and plane (width × the data's rows).
  std::vector<std::pair<std::string, float*>> planes;
  const auto properties = image.properties();
  for (std::size_t c = 0; c < properties.size(); ++c)
    planes.emplace_back(kPropertyChannels[c], properties[c]->data());
  bool haveSurfaces = true;
  for (const char* name : kSurfaceChannels) haveSurfaces &= channelIndex(name) >= 0;
  if (haveSurfaces) {
    image.addSurfaceChannels();
    const auto surfaces = image.surfaces();
    for (std::size_t c = 0; c < surfaces.size(); ++c)
      planes.emplace_back(kSurfaceChannels[c], surfaces[c]->data());
  }
  // Attributes (docs/design.md §1b): name.peak and name.mean come in pairs. A lone half (an
  // edited file) is refused by name, not read as no attribute at all.
  for (const std::string& name : spec.channelNames) {
    const bool isMean = name.size() > 5 && name.compare(name.size() - 5, 5, ".mean") == 0;
    if (isMean && channelIndex(attributeChannel(name.substr(0, name.size() - 5), false)) < 0)
      throw InputError(path, "",
                       "has channel \"" + name + "\" without \"" +
                           attributeChannel(name.substr(0, name.size() - 5), false) +
                           "\": an attribute's properties come in pairs");
    const std::string attribute = attributeOfPeakChannel(name);
    if (attribute.empty()) continue;
    if (channelIndex(attributeChannel(attribute, true)) < 0)
      throw InputError(path, "",
                       "has channel \"" + name + "\" without \"" +
                           attributeChannel(attribute, true) +
                           "\": an attribute's properties come in pairs");
    image.attributes.push_back({attribute, std::vector<float>(image.pixelCount()),
                                std::vector<float>(image.pixelCount())});
  }
  for (AttributeChannels& a : image.attributes) {  // pointers taken once the list is whole
    planes.emplace_back(attributeChannel(a.name, false), a.peak.data());
    planes.emplace_back(attributeChannel(a.name, true), a.mean.data());
  }
  if (exr) {
    if (const std::string error = reader.readChannels(image.height, planes); !error.empty())
      throw InputError(path, "", oneLine(error));
  } else {
    for (const auto& [name, plane] : planes) {
      const std::size_t k = std::size_t(channelIndex(name));
      for (std::size_t i = 0; i < image.pixelCount(); ++i) plane[i] = pixels[i * spec.channels + k];
    }
  }
  metadata = std::move(spec.strings);
  return image;
}

}  // namespace fieldray
