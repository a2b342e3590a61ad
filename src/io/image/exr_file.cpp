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
#include <tbb/global_control.h>

#include <algorithm>
#include <exception>
#include <fstream>
#include <memory>
#include <stdexcept>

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

/// OpenEXR's input over a stream of the file, decompressing on its pool (a 512² property
/// image's blocks were a third of `fieldray color` on one thread).
struct ExrReader::Open {
  std::ifstream is;
  std::unique_ptr<Imf::StdIFStream> stream;
  std::unique_ptr<Imf::InputFile> in;
};

ExrReader::ExrReader() = default;
ExrReader::~ExrReader() = default;

bool ExrReader::isExr(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::int32_t magic = 0;
  in.read(reinterpret_cast<char*>(&magic), 4);
  return in && magic == 20000630;
}

std::string ExrReader::open(const std::string& file, std::size_t maxPixels) {
  try {
    open_ = std::make_unique<Open>();
    open_->is.open(file, std::ios::binary);
    if (!open_->is) return "cannot open the file";
    open_->stream = std::make_unique<Imf::StdIFStream>(open_->is, file.c_str());
    // As many threads as TBB may use (`--threads`), as the writer's compression does.
    const int workers = int(tbb::global_control::active_value(
        tbb::global_control::max_allowed_parallelism));
    if (workers > 1 && Imf::globalThreadCount() != workers) Imf::setGlobalThreadCount(workers);
    open_->in = std::make_unique<Imf::InputFile>(*open_->stream, std::max(1, workers));
    const Imf::Header& header = open_->in->header();
    const Imath::Box2i window = header.dataWindow();
    const long long w = (long long)window.max.x - window.min.x + 1;
    const long long h = (long long)window.max.y - window.min.y + 1;
    if (w < 1 || h < 1 || double(w) * double(h) > double(maxPixels))
      return "a data window of " + std::to_string(w) + " x " + std::to_string(h) + " pixels";
    header_ = ExrImage{};
    header_.width = int(w), header_.height = int(h);
    for (auto c = header.channels().begin(); c != header.channels().end(); ++c) {
      if (c.channel().xSampling != 1 || c.channel().ySampling != 1)
        return std::string("channel ") + c.name() + " is subsampled";
      header_.channelNames.push_back(c.name());
    }
    for (auto a = header.begin(); a != header.end(); ++a) {
      if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&a.attribute()))
        header_.strings.emplace_back(a.name(), text->value());
      else if (const auto* number = dynamic_cast<const Imf::IntAttribute*>(&a.attribute()))
        header_.ints.emplace_back(a.name(), number->value());
    }
  } catch (const std::exception& e) {
    open_.reset();
    return std::string("cannot read the EXR file: ") + e.what();
  }
  return "";
}

std::string ExrReader::readChannels(int rows,
                                    const std::vector<std::pair<std::string, float*>>& planes) {
  if (!open_ || !open_->in) return "no EXR file open";
  try {
    const Imath::Box2i window = open_->in->header().dataWindow();
    if (rows < 1 || rows > header_.height) return "asked for " + std::to_string(rows) + " rows";
    // Each plane's base is placed so that the data window's corner lands at plane[0].
    Imf::FrameBuffer frame;
    const std::size_t x = sizeof(float), y = x * std::size_t(header_.width);
    for (const auto& [name, plane] : planes) {
      if (!open_->in->header().channels().findChannel(name)) return "no channel " + name;
      char* base = reinterpret_cast<char*>(plane) -
                   std::ptrdiff_t(window.min.x) * std::ptrdiff_t(x) -
                   std::ptrdiff_t(window.min.y) * std::ptrdiff_t(y);
      frame.insert(name, Imf::Slice(Imf::FLOAT, base, x, y));
    }
    open_->in->setFrameBuffer(frame);
    open_->in->readPixels(window.min.y, window.min.y + rows - 1);
  } catch (const std::exception& e) {
    return std::string("cannot read the EXR file: ") + e.what();
  }
  return "";
}

}  // namespace fieldray
