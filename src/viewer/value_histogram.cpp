#include "value_histogram.h"

#include <algorithm>
#include <cmath>

namespace fieldray {

ValueHistogram valueHistogram(const SceneData& data, int bins, int lattice) {
  ValueHistogram h;
  const ValueRange r = data.valueRange();
  h.lo = r.lo;
  h.hi = r.hi;
  h.counts.assign(std::size_t(bins), 0);
  const Vec3d lo = data.extentMin, size = data.extentMax - data.extentMin;
  const double width = h.hi > h.lo ? (h.hi - h.lo) / bins : 1;
  std::visit(
      [&](const auto& field) {
        // Rays along x through the lattice's rows: one sampler per row, samples at its nodes.
        for (int k = 0; k < lattice; ++k)
          for (int j = 0; j < lattice; ++j) {
            const Vec3d start =
                lo + Vec3d(0, size.y() * (j + 0.5) / lattice, size.z() * (k + 0.5) / lattice);
            const auto sampler = field.raySampler(WorldRay(start, Vec3d(1, 0, 0)));
            for (int i = 0; i < lattice; ++i) {
              const double v = sampler.value(size.x() * (i + 0.5) / lattice);
              if (!std::isfinite(v)) continue;
              const int b = std::clamp(int((v - h.lo) / width), 0, bins - 1);
              h.counts[std::size_t(b)] += 1;
            }
          }
      },
      data.field);
  return h;
}

}  // namespace fieldray
