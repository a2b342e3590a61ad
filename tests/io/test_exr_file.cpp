// The core's EXR writer (exr_file.h) against OpenEXR's own reader, on channels the test fills.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfThreading.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "fieldray/io/image/exr_file.h"
#include "fieldray/io/image/image_io.h"
#include "fieldray/util/error.h"
#include "test_util.h"

namespace fieldray {
namespace {

std::string bytesOf(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// 90 × 70: rows that fill four 16-row ZIP blocks and part of a fifth; values that do not repeat,
// so every block holds data of its own.
TEST(ExrFile, CompressedOnTheGivenThreadsTheFileIsTheSameAndReadsBackExactly) {
  test::TempDir dir;
  const int w = 90, h = 70;
  std::vector<float> rgb(std::size_t(w) * h * 3), plane(std::size_t(w) * h);
  for (std::size_t n = 0; n < rgb.size(); ++n) rgb[n] = float(std::sin(0.01 * double(n)) * 3);
  for (std::size_t n = 0; n < plane.size(); ++n) plane[n] = float(n) * 0.25f - 7;
  ExrLayout layout{w, h, {}, {{"fieldray:model", "emitter"}}, {{"fieldray:legend_rows", 0}}};
  layout.channels = {{"R", rgb.data(), 3},
                     {"G", rgb.data() + 1, 3},
                     {"B", rgb.data() + 2, 3},
                     {"A", plane.data(), 1}};

  std::uint64_t oneBytes = 0, twoBytes = 0;
  ASSERT_EQ(writeExrFile(layout, 1, dir.file("one.exr"), oneBytes), "");
  EXPECT_EQ(Imf::globalThreadCount(), 0);  // one thread: compressed where it is called
  ASSERT_EQ(writeExrFile(layout, 2, dir.file("two.exr"), twoBytes), "");
  // OpenEXR's pool starts with no workers; the writer gives it the threads it was asked for
  // (before this, every block was compressed on the calling thread).
  EXPECT_EQ(Imf::globalThreadCount(), 2);
  EXPECT_EQ(oneBytes, twoBytes);
  EXPECT_EQ(bytesOf(dir.file("one.exr")), bytesOf(dir.file("two.exr")));
  EXPECT_EQ(bytesOf(dir.file("two.exr")).size(), twoBytes);

  Imf::InputFile in(dir.file("two.exr").c_str());
  EXPECT_EQ(in.header().compression(), Imf::ZIP_COMPRESSION);
  std::vector<float> back(std::size_t(w) * h * 4, -1);
  Imf::FrameBuffer frame;
  const char* names[4] = {"R", "G", "B", "A"};
  for (int c = 0; c < 4; ++c)
    frame.insert(names[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(back.data() + c),
                                      4 * sizeof(float), 4 * sizeof(float) * w));
  in.setFrameBuffer(frame);
  in.readPixels(0, h - 1);
  for (std::size_t p = 0; p < std::size_t(w) * h; ++p) {
    for (int c = 0; c < 3; ++c) ASSERT_EQ(back[4 * p + c], rgb[3 * p + c]) << p;
    ASSERT_EQ(back[4 * p + 3], plane[p]) << p;
  }
  Imf::setGlobalThreadCount(0);  // as the process found it
}

TEST(ExrFile, AnAttributeHalfWithoutItsPairIsRefusedByName) {
  // An edited property image holding T.mean alone was read as having no attribute at all, so
  // a colour on T.mean said "attribute channels: none".
  test::TempDir dir;
  const int w = 4, h = 3;
  const std::vector<float> rgb(3 * w * h, 0.5f), ones(w * h, 1.0f);
  for (const char* lone : {"T.mean", "T.peak"}) {
    std::vector<NamedChannel> channels;
    for (const char* c : kPropertyChannels) channels.push_back({c, &ones});
    channels.push_back({lone, &ones});
    writeImages({dir.file("p.exr")}, w, h, rgb, channels, {});
    ImageMetadata meta;
    try {
      readPropertyImage(dir.file("p.exr"), meta);
      ADD_FAILURE() << lone << " alone was read";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(lone), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("pairs"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace fieldray
