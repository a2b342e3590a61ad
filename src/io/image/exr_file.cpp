// EXR writing and reading through OpenEXR, in the core (exr_file.h says why not OpenImageIO).
#include "fieldray/io/image/exr_file.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>

#include <algorithm>
#include <exception>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <thread>

namespace fieldray {

std::string writeExrFile(const ExrLayout& layout, int threads, const std::string& file,
                         std::uint64_t& bytes) {
  try {
    Imf::Header header(layout.width, layout.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    // zlib's fastest level: lossless as any, 2 % larger than the default on smoke 512², and the
    // whole render to .exr 1.22–1.23× its PNG instead of 1.29× (best of 9, this machine).
    header.zipCompressionLevel() = 1;
    for (const ExrChannel& c : layout.channels)
      header.channels().insert(c.name, Imf::Channel(Imf::FLOAT));
    for (const auto& [key, value] : layout.strings) header.insert(key, Imf::StringAttribute(value));
    for (const auto& [key, value] : layout.ints) header.insert(key, Imf::IntAttribute(value));
    Imf::FrameBuffer frame;
    for (const ExrChannel& c : layout.channels) {
      char* base = const_cast<char*>(reinterpret_cast<const char*>(c.base));  // OpenEXR reads only
      const std::size_t x = c.stride * sizeof(float);
      frame.insert(c.name, Imf::Slice(Imf::FLOAT, base, x, x * std::size_t(layout.width)));
    }
    // OpenEXR compresses on its own global pool, which has no workers until it is given some:
    // without this, the blocks were compressed on the calling thread (56 ms of smoke 512²'s
    // whole-process 0.28 s). The workers persist until exit, so later writes reuse them.
    const int workers = threads > 1 ? threads : 0;
    if (Imf::globalThreadCount() != workers) Imf::setGlobalThreadCount(workers);
    std::ofstream os(file, std::ios::binary | std::ios::trunc);
    Imf::StdOFStream stream(os, file.c_str());  // throws on a failed write
    {
      Imf::OutputFile out(stream, header, std::max(1, threads));
      out.setFrameBuffer(frame);
      out.writePixels(layout.height);
    }  // the line-offset table is written here
    bytes = stream.tellp();
    os.close();
    if (!os) return "cannot write the EXR file (disk full or a file-size limit?)";
  } catch (const std::exception& e) {
    return std::string("cannot write the EXR file: ") + e.what();
  }
  return "";
}

namespace {

/// OpenEXR's input over a stream of `file`, decompressing on its pool of every core (a 512²
/// property image's blocks were a third of `fieldray color` on one thread).
struct ExrInput {
  std::ifstream is;
  std::unique_ptr<Imf::StdIFStream> stream;
  std::unique_ptr<Imf::InputFile> in;
  explicit ExrInput(const std::string& file) : is(file, std::ios::binary) {
    if (!is) throw std::runtime_error("cannot open the file");
    stream = std::make_unique<Imf::StdIFStream>(is, file.c_str());
    const int workers = int(std::max(1u, std::thread::hardware_concurrency()));
    if (Imf::globalThreadCount() < workers) Imf::setGlobalThreadCount(workers);
    in = std::make_unique<Imf::InputFile>(*stream, workers);
  }
};

}  // namespace

std::string readExrHeader(const std::string& file, std::size_t maxPixels, ExrImage& image) {
  try {
    ExrInput input(file);
    const Imf::Header& header = input.in->header();
    const Imath::Box2i window = header.dataWindow();
    const long long w = (long long)window.max.x - window.min.x + 1;
    const long long h = (long long)window.max.y - window.min.y + 1;
    if (w < 1 || h < 1 || double(w) * double(h) > double(maxPixels))
      return "a data window of " + std::to_string(w) + " x " + std::to_string(h) + " pixels";
    image = ExrImage{};
    image.width = int(w), image.height = int(h);
    for (auto c = header.channels().begin(); c != header.channels().end(); ++c) {
      if (c.channel().xSampling != 1 || c.channel().ySampling != 1)
        return std::string("channel ") + c.name() + " is subsampled";
      image.channelNames.push_back(c.name());
    }
    for (auto a = header.begin(); a != header.end(); ++a) {
      if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&a.attribute()))
        image.strings.emplace_back(a.name(), text->value());
      else if (const auto* number = dynamic_cast<const Imf::IntAttribute*>(&a.attribute()))
        image.ints.emplace_back(a.name(), number->value());
    }
  } catch (const std::exception& e) {
    return std::string("cannot read the EXR file: ") + e.what();
  }
  return "";
}

std::string readExrChannels(const std::string& file, int rows,
                            const std::vector<std::pair<std::string, float*>>& planes) {
  try {
    ExrInput input(file);
    const Imath::Box2i window = input.in->header().dataWindow();
    const std::size_t width = std::size_t(window.max.x - window.min.x + 1);
    if (rows < 1 || rows > window.max.y - window.min.y + 1)
      return "asked for " + std::to_string(rows) + " rows";
    // Each plane's base is placed so that the data window's corner lands at plane[0].
    Imf::FrameBuffer frame;
    const std::size_t x = sizeof(float), y = x * width;
    for (const auto& [name, plane] : planes) {
      if (!input.in->header().channels().findChannel(name))
        return "no channel " + name;
      char* base = reinterpret_cast<char*>(plane) - std::ptrdiff_t(window.min.x) * std::ptrdiff_t(x) -
                   std::ptrdiff_t(window.min.y) * std::ptrdiff_t(y);
      frame.insert(name, Imf::Slice(Imf::FLOAT, base, x, y));
    }
    input.in->setFrameBuffer(frame);
    input.in->readPixels(window.min.y, window.min.y + rows - 1);
  } catch (const std::exception& e) {
    return std::string("cannot read the EXR file: ") + e.what();
  }
  return "";
}

}  // namespace fieldray
