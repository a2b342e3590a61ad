// EXR writing through OpenEXR, in the core (exr_file.h says why not OpenImageIO here).
#include "fieldray/io/image/exr_file.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStdIO.h>
#include <ImfStringAttribute.h>
#include <ImfThreading.h>

#include <algorithm>
#include <exception>
#include <fstream>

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

}  // namespace fieldray
