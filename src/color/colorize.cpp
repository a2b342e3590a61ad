#include "fieldray/color/colorize.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fieldray/color/auto_look.h"
#include "fieldray/io/image/image_codec.h"
#include "fieldray/util/error.h"

namespace fieldray {
namespace {

/// The label height of the legend strip below an image of `height` rows.
int labelSize(int width, int height) { return std::max(9, legendRows(width, height) / 5); }

/// Every other tick while neighbouring labels would touch (their width estimated at 0.6 of
/// the font size a character), so the labels never overlap.
void thinTicks(LegendScale& scale, int width, int height) {
  const double bar = 0.8 * width, size = labelSize(width, height);
  const auto overlap = [&] {
    for (std::size_t k = 1; k < scale.ticks.size(); ++k) {
      const double gap = (scale.ticks[k].first - scale.ticks[k - 1].first) * bar;
      const double need = 0.3 * size *
                              double(tickLabel(scale.ticks[k].second).size() +
                                     tickLabel(scale.ticks[k - 1].second).size()) +
                          0.5 * size;
      if (gap < need) return true;
    }
    return false;
  };
  while (scale.ticks.size() > 2 && overlap()) {
    std::vector<std::pair<double, double>> kept;
    for (std::size_t k = 0; k < scale.ticks.size(); k += 2) kept.push_back(scale.ticks[k]);
    scale.ticks = kept;
  }
}

}  // namespace

std::string labelFont() {
  const char* dejavu = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  return std::filesystem::exists(dejavu) ? dejavu : "";
}

std::string tickLabel(double v) {
  const double a = std::abs(v);
  char text[32];
  if (std::isfinite(v) && a != 0 && (a < 1e-3 || a >= 1e4)) {
    int exponent = int(std::floor(std::log10(a)));
    double mantissa = std::round(v / std::pow(10.0, exponent) * 100) / 100;
    if (std::abs(mantissa) >= 10) mantissa /= 10, ++exponent;  // 9.996e4 rounds to 1e5
    std::snprintf(text, sizeof text, "%.3ge%d", mantissa, exponent);
  } else if (a == 0 || !std::isfinite(v)) {
    std::snprintf(text, sizeof text, "%g", v);
  } else {
    // Three significant digits in plain notation, trailing zeros dropped (2000, 12.5, 0.0125).
    const int exponent = int(std::floor(std::log10(a))), decimals = std::max(0, 2 - exponent);
    const double unit = std::pow(10.0, exponent - 2);
    std::snprintf(text, sizeof text, "%.*f", decimals, std::round(v / unit) * unit);
    std::string t = text;
    if (t.find('.') != std::string::npos) {
      t.erase(t.find_last_not_of('0') + 1);
      if (t.back() == '.') t.pop_back();
    }
    return t;
  }
  return text;
}

std::string rangeText(double lo, double hi) { return numberText(lo) + " " + numberText(hi); }

std::vector<float> colorize(const ColorDesc& given, Mode mode, const XrayDesc& xray,
                            const PropertyImage& properties, ColorRanges& ranges,
                            const LegendUnits& units, ColorDesc* used) {
  const ColorDesc color = resolveLook(given, properties, units);
  if (used) *used = color;
  ranges = resolveColorRanges(color, properties);
  if (mode == Mode::Xray) {
    // The attenuated line integral as grey: e^(−τΛ) = 1 − A (dark where dense).
    std::vector<float> rgb(3 * properties.pixelCount());
    for (std::size_t i = 0; i < properties.pixelCount(); ++i) {
      const float v = xray.invert ? properties.A[i] : 1 - properties.A[i];
      rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = v;
    }
    if (color.legend) {
      LegendScale scale = xrayLegendScale(xray, legendTickCount(properties.width));
      drawLegendStrip(rgb, properties.width, properties.height, color.background, scale,
                      [](double x, float out[3]) { out[0] = out[1] = out[2] = float(x); });
    }
    return rgb;
  }
  std::vector<float> rgb = applyColorMap(color, ranges, properties);
  if (color.legend) drawLegend(rgb, properties.width, properties.height, color, ranges, units);
  return rgb;
}

int legendRows(int, int height) { return std::clamp(height / 6, 40, 120); }

namespace {

/// The colour channel the legend explains: the first of hue, value, saturation that a
/// property drives (a constant channel explains nothing).
struct LegendChannel {
  const ChannelDesc* channel = nullptr;
  const ValueRange* range = nullptr;
  enum class Role { Hue, Value, Saturation } role = Role::Hue;
};

LegendChannel varyingChannel(const ColorDesc& color, const ColorRanges& ranges) {
  using Role = LegendChannel::Role;
  if (color.hue.source == ChannelDesc::Source::Property)
    return {&color.hue, &ranges.hue, Role::Hue};
  if (color.value.source == ChannelDesc::Source::Property)
    return {&color.value, &ranges.value, Role::Value};
  if (color.saturation.source == ChannelDesc::Source::Property)
    return {&color.saturation, &ranges.saturation, Role::Saturation};
  return {};
}

/// The bar's colour at x̂ for the channel's role, the other channels at their constants (1
/// where they are properties).
void barColor(const ColorDesc& color, LegendChannel::Role role, double x, float rgb[3]) {
  using Role = LegendChannel::Role;
  auto constant = [](const ChannelDesc& c, double fallback) {
    return c.source == ChannelDesc::Source::Constant ? c.constant : fallback;
  };
  const ChannelDesc& shown = role == Role::Hue          ? color.hue
                             : role == Role::Saturation ? color.saturation
                                                        : color.value;
  x = shapedValue(shown, x);  // the bar runs linearly in the (log) property, as the ticks do
  const double s = role == Role::Saturation ? 1 - x : constant(color.saturation, 1);
  const double v = role == Role::Value ? x : constant(color.value, 1);
  if (color.map == NamedMap::Hsv) {
    const double h = role == Role::Hue ? color.hueLow + (color.hueHigh - color.hueLow) * x
                                       : constant(color.hue, 0);
    hsvToRgb(h, s, v, rgb);
  } else {
    mapToRgb(color.map, role == Role::Hue ? x : constant(color.hue, 0) / 360, s, v, rgb);
  }
}

/// The property value at x̂ of a channel (its scale and inversion undone), in data units.
double dataValue(const ChannelDesc& ch, const ValueRange& r, double x, const LegendUnits& units) {
  if (ch.invert) x = 1 - x;
  const double p =
      ch.logScale && r.lo > 0 ? r.lo * std::pow(r.hi / r.lo, x) : r.lo + x * (r.hi - r.lo);
  if (!ch.attribute.empty()) return p;  // attributes are raw values (docs/design.md §1b)
  switch (propertyInfo(ch.property).unit) {
    case PropertyUnit::Density:
      return units.transfer ? p : units.fieldLo + p * (units.fieldHi - units.fieldLo);
    case PropertyUnit::Length:
      return p * units.worldPerFitted;
    case PropertyUnit::Plain:
      break;
  }
  return p;
}

std::string caption(const ChannelDesc& ch, const LegendUnits& units) {
  if (!ch.attribute.empty()) {
    const bool mean =
        ch.attribute.size() > 5 && ch.attribute.compare(ch.attribute.size() - 5, 5, ".mean") == 0;
    return ch.attribute + (mean ? " (light-weighted mean)" : " (at the density's peak)");
  }
  const PropertyInfo& p = propertyInfo(ch.property);
  const std::string head = std::string(p.name) + ": " + p.caption;
  switch (p.unit) {
    case PropertyUnit::Density:
      return units.transfer ? head + " density (transfer function)"
                            : head + " " + (units.fieldName.empty() ? "value" : units.fieldName) +
                                  " (" +
                                  (units.fieldUnits.empty() ? "data units" : units.fieldUnits) +
                                  ")";
    case PropertyUnit::Length:
      return head + " (world units)";
    case PropertyUnit::Plain:
      break;
  }
  return head;
}

}  // namespace

std::vector<double> niceTicks(double lo, double hi, int count, bool logScale) {
  std::vector<double> ticks;
  if (!std::isfinite(lo) || !std::isfinite(hi)) return ticks;
  if (!(hi > lo)) return {lo};
  if (!std::isfinite(hi - lo)) {  // ±1e308: the width overflows; halve, tick, double
    ticks = niceTicks(lo / 2, hi / 2, count, logScale);
    for (double& v : ticks) v *= 2;
    return ticks;
  }
  if (logScale && lo > 0 && hi / lo >= 10) {
    // Decades; with 2 and 5 times them when the decades alone are fewer than `count`; every
    // other decade while they are far more.
    for (const bool fine : {false, true}) {
      ticks.clear();
      for (int e = int(std::floor(std::log10(lo))); e <= int(std::ceil(std::log10(hi))); ++e)
        for (double m : {1.0, 2.0, 5.0}) {
          const double v = m * std::pow(10.0, e);
          if ((m == 1 || fine) && v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back(v);
        }
      if (int(ticks.size()) >= count) break;
    }
    while (int(ticks.size()) > 2 * count) {
      std::vector<double> thinned;
      for (std::size_t i = 0; i < ticks.size(); i += 2) thinned.push_back(ticks[i]);
      ticks = thinned;
    }
    if (ticks.size() >= 2) return ticks;
    ticks.clear();
  }
  // "Nice numbers" (Heckbert, Graphics Gems 1990): steps of 1, 2 or 5 times a power of ten;
  // the largest that puts at least `count` ticks inside [lo, hi] (the bar has no room outside).
  const double e = std::floor(std::log10(hi - lo));
  for (int k = 0; k < 12; ++k) {
    const double step = (k % 3 == 0 ? 5 : k % 3 == 1 ? 2 : 1) * std::pow(10.0, e - k / 3);
    ticks.clear();
    // i · step: 0.3, not 0.30000000000000004 summed. Far from 0 a narrow range's multiples
    // may round together (1e300 … 1e300·(1 + 1e-14)): kept once each, in order.
    for (long i = long(std::ceil(lo / step - 1e-9)); i * step <= hi + 1e-9 * step; ++i) {
      const double v = double(i) * step;
      if (ticks.empty() || v > ticks.back()) ticks.push_back(v);
      if (ticks.size() > 64) break;  // the next, larger step is used instead
    }
    if (int(ticks.size()) >= count) break;
  }
  return ticks;
}

LegendScale legendScale(const ColorDesc& color, const ColorRanges& ranges, const LegendUnits& units,
                        int ticks) {
  LegendScale scale;
  const LegendChannel varying = varyingChannel(color, ranges);
  if (!varying.channel) {
    scale.caption = "constant colour";
    return scale;
  }
  scale.channel = varying.role == LegendChannel::Role::Hue     ? "hue"
                  : varying.role == LegendChannel::Role::Value ? "value"
                                                               : "saturation";
  const auto valueAt = [&](double f) {
    return dataValue(*varying.channel, *varying.range, f, units);
  };
  const double v0 = valueAt(0), v1 = valueAt(1);
  const bool logBar = varying.channel->logScale && varying.range->lo > 0;
  for (double v : niceTicks(std::min(v0, v1), std::max(v0, v1), ticks, logBar)) {
    // The bar position of v: dataValue is monotonic in f (either way), so bisect.
    double a = 0, b = 1;
    const bool rising = v1 >= v0;
    for (int i = 0; i < 60; ++i) {
      const double m = 0.5 * (a + b);
      ((valueAt(m) < v) == rising ? a : b) = m;
    }
    scale.ticks.emplace_back(0.5 * (a + b), v);
  }
  std::sort(scale.ticks.begin(), scale.ticks.end());
  scale.caption = caption(*varying.channel, units);
  if (varying.channel->logScale) scale.caption += ", log scale";
  return scale;
}

int legendTickCount(int width) { return width >= 480 ? 5 : 3; }

void addLegendMetadata(ImageMetadata& metadata, Mode mode, const XrayDesc& xray,
                       const ColorDesc& color, const ColorRanges& ranges, const LegendUnits& units,
                       int width, int height) {
  if (!color.legend) return;
  LegendScale scale = mode == Mode::Xray
                          ? xrayLegendScale(xray, legendTickCount(width))
                          : legendScale(color, ranges, units, legendTickCount(width));
  thinTicks(scale, width, height);  // the ticks drawn
  addLegendTicks(metadata, scale);
}

LegendScale xrayLegendScale(const XrayDesc& xray, int ticks) {
  // The grey is the transmittance e^(−τΛ) = 1 − A, or A itself when inverted: 0 to 1 either way.
  return linearLegendScale(
      0, 1, ticks,
      xray.invert ? "x-ray: opacity 1 - exp(-tau L)" : "x-ray: transmittance exp(-tau L)");
}

void addLegendTicks(ImageMetadata& metadata, const LegendScale& scale) {
  std::string list = "[";
  for (const auto& [at, value] : scale.ticks)
    list += (list.size() > 1 ? ", " : "") + (std::isfinite(value) ? numberText(value) : "null");
  metadata.emplace_back("fieldray:legend_ticks", list + "]");
}

void drawLegend(std::vector<float>& rgb, int width, int height, const ColorDesc& color,
                const ColorRanges& ranges, const LegendUnits& units) {
  const LegendChannel::Role role = varyingChannel(color, ranges).role;
  LegendScale scale = legendScale(color, ranges, units, legendTickCount(width));
  drawLegendStrip(rgb, width, height, color.background, scale,
                  [&](double x, float out[3]) { barColor(color, role, x, out); });
}

void drawLegendStrip(std::vector<float>& rgb, int width, int height, const Vec3d& background,
                     LegendScale& scale, const LegendBarFn& bar) {
  thinTicks(scale, width, height);
  const int rows = legendRows(width, height);
  rgb.resize(3 * std::size_t(width) * (height + rows));
  for (std::size_t i = 3 * std::size_t(width) * height; i < rgb.size(); i += 3)
    for (int c = 0; c < 3; ++c) rgb[i + c] = float(background[c]);
  const ImageCodec& codec = imageCodec();
  const std::string font = labelFont();
  const int size = labelSize(width, height);
  auto label = [&](int x, int y, const std::string& text, int align) {
    CodecText t;
    t.x = x;
    t.y = y;
    t.size = size;
    t.text = text;
    t.font = font;
    t.align = align;
    codec.drawText(rgb.data(), width, height + rows, t);
  };
  const int x0 = width / 10, x1 = width - width / 10;
  if (scale.ticks.empty() || !bar) {
    label(x0, height + rows / 2, scale.caption, -1);
    return;
  }
  const int barTop = height + rows / 8, barBottom = barTop + rows / 4;
  for (int y = barTop; y < barBottom; ++y)
    for (int x = x0; x < x1; ++x)
      bar(double(x - x0) / std::max(1, x1 - x0 - 1), &rgb[3 * (std::size_t(y) * width + x)]);
  for (std::size_t k = 0; k < scale.ticks.size(); ++k) {
    const auto [f, value] = scale.ticks[k];
    const int x = std::min(x1 - 1, x0 + int(std::lround(f * (x1 - x0 - 1))));
    for (int y = barBottom; y < barBottom + std::max(2, rows / 16); ++y)
      for (int c = 0; c < 3; ++c) rgb[3 * (std::size_t(y) * width + x) + c] = 1;
    // Centred under its tick unless that would run off the strip.
    const int half = int(tickLabel(value).size()) * size / 4;
    label(x, barBottom + rows / 16 + size, tickLabel(value),
          x - half < 0        ? -1
          : x + half >= width ? 1
                              : 0);
  }
  label(width / 2, height + rows - rows / 10, scale.caption, 0);
}

LegendScale linearLegendScale(double lo, double hi, int ticks, const std::string& caption) {
  LegendScale scale;
  scale.caption = caption;
  for (double v : niceTicks(std::min(lo, hi), std::max(lo, hi), ticks, false))
    scale.ticks.emplace_back(hi != lo ? (v - lo) / (hi - lo) : 0.5, v);
  std::sort(scale.ticks.begin(), scale.ticks.end());
  return scale;
}

void checkAttributeChannels(const ColorDesc& color, const std::vector<std::string>& attributes,
                            const std::string& file, const std::string& whose) {
  const std::pair<const ChannelDesc*, const char*> channels[] = {
      {&color.hue, "color.hue"},
      {&color.saturation, "color.saturation"},
      {&color.value, "color.value"}};
  std::string names;
  for (const std::string& a : attributes)
    names +=
        (names.empty() ? "" : ", ") + attributeChannel(a, false) + ", " + attributeChannel(a, true);
  for (const auto& [ch, path] : channels) {
    if (ch->source != ChannelDesc::Source::Property || ch->attribute.empty()) continue;
    const std::string& wanted = ch->attribute;  // (a structured binding cannot be captured)
    const bool found = std::any_of(attributes.begin(), attributes.end(), [&](const std::string& a) {
      return wanted == attributeChannel(a, false) || wanted == attributeChannel(a, true);
    });
    if (!found)
      throw InputError(file, path,
                       "no attribute property \"" + ch->attribute + "\" (" + whose +
                           (names.empty() ? std::string(": none") : " give " + names) + ")");
  }
}

void addColorMetadata(ImageMetadata& metadata, const std::string& sceneJson, const ColorDesc& used,
                      const ColorRanges& ranges) {
  metadata.emplace_back("fieldray:scene", sceneJson);
  metadata.emplace_back("fieldray:color", colorToJson(used).dump());
  metadata.emplace_back("fieldray:range:hue", rangeText(ranges.hue.lo, ranges.hue.hi));
  metadata.emplace_back("fieldray:range:saturation",
                        rangeText(ranges.saturation.lo, ranges.saturation.hi));
  metadata.emplace_back("fieldray:range:value", rangeText(ranges.value.lo, ranges.value.hi));
  metadata.emplace_back("Software", "fieldray");
}

}  // namespace fieldray
