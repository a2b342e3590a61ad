#include <algorithm>
#include <cmath>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"

namespace fieldray {

bool finiteMinMax(const float* values, std::size_t count, double& lo, double& hi) {
  float mn = INFINITY, mx = -INFINITY;
  for (std::size_t i = 0; i < count; ++i) {
    const float v = values[i];
    if (!std::isfinite(v)) continue;
    mn = std::min(mn, v);
    mx = std::max(mx, v);
  }
  lo = mn;
  hi = mx;
  return mn <= mx;
}

void replaceNonFinite(float* values, std::size_t count, double lo, double hi) {
  for (std::size_t i = 0; i < count; ++i)
    if (!std::isfinite(values[i]))
      values[i] = values[i] > 0 ? float(hi) : float(lo);  // NaN fails "> 0"
}

void normalizeGridSamples(GridField& field, const FieldDesc& desc) {
  double lo, hi;
  float* values = field.samples.data();
  if (!finiteMinMax(values, field.samples.size(), lo, hi))
    throw InputError(desc.file, desc.path + ".file", "no finite sample in the data");
  replaceNonFinite(values, field.samples.size(), lo, hi);
  field.valueRange = {lo, hi};
}

}  // namespace fieldray
