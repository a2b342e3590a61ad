// A small IEEE-float, inline-sorted SEG-Y cube written from scratch by a test (no segyio).
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <string>

#include "test_util.h"

namespace fieldray::test {

inline void putBigEndian(std::string& buf, std::size_t offset, std::uint32_t v, int bytes) {
  for (int b = 0; b < bytes; ++b) buf[offset + b] = char((v >> (8 * (bytes - 1 - b))) & 0xff);
}

/// A trace's position as the headers hold it: CDP x and y integers, and the coordinate
/// scalar (a negative one divides).
struct TracePosition {
  std::int32_t x = 0, y = 0;
  std::int16_t scalar = 0;
};

/// value(crossline, inline, sample) of a cube of inlines × crosslines traces; `position`
/// (inline, crossline), when given, fills the CDP coordinates (else they stay 0).
inline void writeSegy(const std::string& path, int inlines, int crosslines, int samples,
                      float (*value)(int, int, int),
                      const std::function<TracePosition(int, int)>& position = {}) {
  std::string file = std::string(3200, ' ') + std::string(400, '\0');
  putBigEndian(file, 3200 + 16, 4000, 2);     // sample interval (µs)
  putBigEndian(file, 3200 + 20, samples, 2);  // samples per trace
  putBigEndian(file, 3200 + 24, 5, 2);        // format 5: IEEE float
  for (int il = 0; il < inlines; ++il)
    for (int xl = 0; xl < crosslines; ++xl) {
      std::string trace(240 + 4 * samples, '\0');
      putBigEndian(trace, 188, 100 + il, 4);
      putBigEndian(trace, 192, 500 + xl, 4);
      putBigEndian(trace, 114, samples, 2);
      if (position) {
        const TracePosition p = position(il, xl);
        putBigEndian(trace, 70, std::uint16_t(p.scalar), 2);
        putBigEndian(trace, 180, std::uint32_t(p.x), 4);
        putBigEndian(trace, 184, std::uint32_t(p.y), 4);
      }
      for (int k = 0; k < samples; ++k) {
        const float v = value(xl, il, k);
        std::uint32_t bits;
        std::memcpy(&bits, &v, 4);
        putBigEndian(trace, 240 + 4 * k, bits, 4);
      }
      file += trace;
    }
  test::writeText(path, file);
}

}  // namespace fieldray::test
