#include <algorithm>
#include <cmath>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/util/error.h"

namespace fieldray {

bool finiteMinMax(const float* values, std::size_t count, double& lo, double& hi,
                  std::uint64_t* nonFinite) {
  float mn = INFINITY, mx = -INFINITY;
  std::uint64_t skipped = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const float v = values[i];
    if (!std::isfinite(v)) {
      ++skipped;
      continue;
    }
    mn = std::min(mn, v);
    mx = std::max(mx, v);
  }
  lo = mn;
  hi = mx;
  if (nonFinite) *nonFinite = skipped;
  return mn <= mx;
}

void replaceNonFinite(float* values, std::size_t count, double lo, double hi) {
  for (std::size_t i = 0; i < count; ++i)
    if (!std::isfinite(values[i]))
      values[i] = values[i] > 0 ? float(hi) : float(lo);  // NaN fails "> 0"
}

bool magnitudeOf(const FieldDesc& desc, double lo, double hi, const FieldInfo& info) {
  switch (desc.value) {
    case FieldDesc::Value::Abs:
      return true;
    case FieldDesc::Value::Auto:
      return !desc.slab && signedAmplitude(lo, hi, info);  // a slab's ranks decide together
    case FieldDesc::Value::Raw:
    case FieldDesc::Value::Envelope:  // segy's own, made by its reader
      break;
  }
  return false;
}

void normalizeGridSamples(GridField& field, const FieldDesc& desc) {
  float* values = field.samples.data();
  const std::size_t count = field.samples.size();
  double lo, hi;
  std::uint64_t nonFinite = 0;
  finiteMinMax(values, count, lo, hi, &nonFinite);  // one pass: a 256³ scan is ~15 ms
  if (!(lo <= hi) && !desc.slab)
    throw InputError(desc.file, desc.path + ".file", "no finite sample in the data");
  field.info.finiteLo = lo, field.info.finiteHi = hi;
  field.info.nonFinite = nonFinite;
  bool changed = false;
  if (nonFinite) {
    const ValueRange as = desc.nonFiniteAs ? *desc.nonFiniteAs : ValueRange{lo, hi};
    if (as.lo <= as.hi) replaceNonFinite(values, count, as.lo, as.hi);
    changed = desc.nonFiniteAs.has_value();
  }
  if (magnitudeOf(desc, lo, hi, field.info)) {
    for (std::size_t i = 0; i < count; ++i) values[i] = std::abs(values[i]);
    markMagnitude(field.info);
    changed = true;
  }
  // The samples' own finite extremes (a slab with substitutes given may hold the whole's).
  if (changed) finiteMinMax(values, count, lo, hi);
  field.valueRange = {lo, hi};
}

void markMagnitude(FieldInfo& info) {
  info.magnitude = true;
  info.name = "|" + (info.name.empty() ? std::string("value") : info.name) + "|";
}

}  // namespace fieldray
