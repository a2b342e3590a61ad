// A small IEEE-float, inline-sorted SEG-Y cube written from scratch by a test (no segyio).
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include "test_util.h"

namespace fieldray::test {

inline void putBigEndian(std::string& buf, std::size_t offset, std::uint32_t v, int bytes) {
  for (int b = 0; b < bytes; ++b) buf[offset + b] = char((v >> (8 * (bytes - 1 - b))) & 0xff);
}

/// value(crossline, inline, sample) of a cube of inlines × crosslines traces.
inline void writeSegy(const std::string& path, int inlines, int crosslines, int samples,
                      float (*value)(int, int, int)) {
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
