// What makes a first picture one a user keeps, measured (the quick-look issue's bar): how much
// of the frame the data covers and spans, how bright and how contrasted the covered pixels are,
// how many are blown out, and how many neighbours jump in saturation (false-colour patches).
// Shared by the first-picture tests and tests/bench/quick_looks.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace fieldray::test {

inline constexpr double kVisibleOpacity = 0.01;

struct PictureMetrics {
  /// Share of the frame the data visibly covers: opacity A of at least kVisibleOpacity (a
  /// Gaussian's tail gives A > 0 across the whole extent, and nobody sees 1e-12).
  double coverage = 0;
  double span = 0;  ///< the covered pixels' bounding box over the frame, the larger side
  double medianLuminance = 0, contrast = 0;  ///< of covered pixels (Rec. 709); p95 − p5
  double blownOut = 0;  ///< share of covered pixels with a channel at 1 (8-bit 255)
  double patches = 0;   ///< share of covered neighbour pairs whose saturation jumps > 0.25
};

/// `rgb`: interleaved, width × height (legend rows below are ignored); `A`: the opacity.
inline PictureMetrics measurePicture(const std::vector<float>& rgb, const std::vector<float>& A,
                                     int width, int height) {
  PictureMetrics m;
  const std::size_t n = std::size_t(width) * height;
  std::vector<double> lum, sat(n);
  int x0 = width, x1 = -1, y0 = height, y1 = -1;
  std::size_t covered = 0, blown = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = &rgb[3 * i];
    const double mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
    sat[i] = mx > 0 ? (mx - mn) / mx : 0;
    if (!(A[i] >= kVisibleOpacity)) continue;
    ++covered;
    const int x = int(i % width), y = int(i / width);
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    lum.push_back(0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]);
    blown += mx >= 254.5 / 255;
  }
  if (!covered) return m;
  m.coverage = double(covered) / n;
  m.span = std::max(double(x1 - x0 + 1) / width, double(y1 - y0 + 1) / height);
  std::sort(lum.begin(), lum.end());
  const auto at = [&](double q) { return lum[std::size_t(std::lround(q * (lum.size() - 1)))]; };
  m.medianLuminance = at(0.5);
  m.contrast = at(0.95) - at(0.05);
  m.blownOut = double(blown) / covered;
  std::size_t pairs = 0, jumps = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t i = std::size_t(y) * width + x;
      for (const std::size_t j : {x + 1 < width ? i + 1 : i, y + 1 < height ? i + width : i}) {
        if (j == i || !(A[i] >= kVisibleOpacity) || !(A[j] >= kVisibleOpacity)) continue;
        ++pairs;
        jumps += std::abs(sat[i] - sat[j]) > 0.25;
      }
    }
  m.patches = pairs ? double(jumps) / pairs : 0;
  return m;
}

}  // namespace fieldray::test
