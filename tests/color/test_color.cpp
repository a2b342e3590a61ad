// Named colour maps against their published tables, the log scale on a known ramp, and the
// legend (docs/design.md §3).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "color_util.h"
#include "fieldray/color/color_map.h"
#include "fieldray/color/colorize.h"
#include "fieldray/scene/json_reader.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"
#include "test_util.h"

namespace fieldray {
namespace {

using json = nlohmann::json;

using test::color;

void expectColor(NamedMap map, double x, double r, double g, double b) {
  float rgb[3];
  sampleNamedMap(map, x, rgb);
  EXPECT_NEAR(rgb[0], r, 1e-6) << namedMapName(map) << " at " << x;
  EXPECT_NEAR(rgb[1], g, 1e-6) << namedMapName(map) << " at " << x;
  EXPECT_NEAR(rgb[2], b, 1e-6) << namedMapName(map) << " at " << x;
}

TEST(ColorMaps, KnotsEqualThePublishedTables) {
  // Spot values typed from the published tables (matplotlib's _cm_listed.py and Moreland's
  // CoolWarmFloat33.csv), independently of the transcribed tables.
  expectColor(NamedMap::Viridis, 0, 0.267004, 0.004874, 0.329415);
  expectColor(NamedMap::Viridis, 128 / 255.0, 0.127568, 0.566949, 0.550556);
  expectColor(NamedMap::Viridis, 1, 0.993248, 0.906157, 0.143936);
  expectColor(NamedMap::Magma, 0, 0.001462, 0.000466, 0.013866);
  expectColor(NamedMap::Magma, 1, 0.987053, 0.991438, 0.749504);
  expectColor(NamedMap::Inferno, 1, 0.988362, 0.998364, 0.644924);
  expectColor(NamedMap::Cividis, 0, 0.0, 0.135112, 0.304751);
  expectColor(NamedMap::Cividis, 1, 0.995737, 0.909344, 0.217772);
  expectColor(NamedMap::Turbo, 0, 0.18995, 0.07176, 0.23217);
  expectColor(NamedMap::Turbo, 1, 0.4796, 0.01583, 0.01055);
  expectColor(NamedMap::Coolwarm, 0, 0.2298057, 0.298717966, 0.753683153);
  expectColor(NamedMap::Coolwarm, 0.5, 0.865395197, 0.86541021, 0.865395561);
  expectColor(NamedMap::Coolwarm, 1, 0.705673158, 0.01555616, 0.150232812);
  expectColor(NamedMap::Grey, 0.25, 0.25, 0.25, 0.25);
  for (NamedMap map : {NamedMap::Viridis, NamedMap::Magma, NamedMap::Inferno, NamedMap::Cividis,
                       NamedMap::Turbo, NamedMap::Coolwarm}) {
    const MapTable table = mapTable(map);
    EXPECT_EQ(table.count, map == NamedMap::Coolwarm ? 33 : 256);
    for (int i = 0; i < table.count; ++i) {
      float rgb[3];
      sampleNamedMap(map, i / double(table.count - 1), rgb);  // at a knot: the knot exactly
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(rgb[c], table.rgb[i][c], 1e-7) << i;
    }
    // Half way between two knots: their mean.
    float mid[3];
    sampleNamedMap(map, 10.5 / (table.count - 1), mid);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(mid[c], 0.5 * (table.rgb[10][c] + table.rgb[11][c]), 1e-7);
  }
}

TEST(ColorMaps, NamesAndErrors) {
  EXPECT_EQ(color({{"map", "viridis"}}).map, NamedMap::Viridis);
  EXPECT_EQ(color(json::object()).map, NamedMap::Hsv);
  try {
    color({{"map", "jet"}});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("color.map: unknown colour map \"jet\" (hsv, viridis"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(color({{"hue", {{"property", "M"}, {"range", {0, 1}}, {"scale", "log"}}}}),
               InputError);  // a log range must be positive
}

PropertyImage ramp(int width) {
  PropertyImage img(width, 1);
  for (int x = 0; x < width; ++x) {
    img.M[x] = float(std::pow(10.0, 3.0 * x / (width - 1)));  // 1 … 1000
    img.D[x] = img.I[x] = img.C[x] = 1;
    img.A[x] = 1;
  }
  return img;
}

TEST(ColorMaps, ALogScaleOfADecadeRampIsLinearInTheExponent) {
  const PropertyImage img = ramp(31);
  for (const json& block :
       {json{{"map", "grey"}, {"scale", "log"}, {"hue", "M"}, {"saturation", 1}, {"value", 1}},
        json{{"map", "grey"},
             {"hue", {{"property", "M"}, {"scale", "log"}, {"range", {1, 1000}}}},
             {"saturation", 1},
             {"value", 1}}}) {
    ColorRanges ranges;
    const std::vector<float> rgb = colorize(color(block), Mode::Emitter, {}, img, ranges);
    EXPECT_NEAR(ranges.hue.lo, 1, 1e-6);
    EXPECT_NEAR(ranges.hue.hi, 1000, 1e-3);
    for (int x = 0; x < 31; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgb[3 * x + c], x / 30.0, 2e-6) << x;
  }
  // Linear: the same ramp is bunched at the top.
  ColorRanges ranges;
  const std::vector<float> linear =
      colorize(color({{"map", "grey"}, {"hue", "M"}, {"saturation", 1}, {"value", 1}}),
               Mode::Emitter, {}, img, ranges);
  EXPECT_NEAR(linear[3 * 10], (10 - 1) / 999.0, 1e-6);
}

TEST(ColorMaps, SaturationAndValueFadeAndScaleAMapsColour) {
  float full[3], faded[3], dark[3];
  sampleNamedMap(NamedMap::Turbo, 0.7, full);
  mapToRgb(NamedMap::Turbo, 0.7, 0, 1, faded);
  mapToRgb(NamedMap::Turbo, 0.7, 1, 0.5, dark);
  const double grey = 0.2126 * full[0] + 0.7152 * full[1] + 0.0722 * full[2];
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(faded[c], grey, 1e-6);
    EXPECT_NEAR(dark[c], 0.5 * full[c], 1e-6);
  }
}

TEST(Legend, LabelsAreShortAndNeverTouch) {
  // The labels colour.js writes (the browser test holds it to the same list).
  const std::pair<double, const char*> labels[] = {
      {1.01e-5, "1.01e-5"}, {0.0123, "0.0123"}, {0, "0"},        {2.5, "2.5"}, {123456, "1.23e5"},
      {-4e-7, "-4e-7"},     {2000, "2000"},     {9996, "10000"}, {0.5, "0.5"}};
  for (const auto& [v, text] : labels) EXPECT_EQ(tickLabel(v), text) << v;
  // M over [1500, 9000] in data units: 2000 … 8000 fit 160 pixels; 100 pixels (a bar of 80,
  // 21 pixels a step for labels of 9-pixel type) keep every other one.
  PropertyImage img(1, 1);
  ColorRanges ranges;
  ranges.hue = {0, 1};
  LegendUnits units;
  units.fieldLo = 1500;
  units.fieldHi = 9000;
  const ColorDesc c = color({{"hue", "M"}, {"legend", true}});
  const auto ticks = [&](int width) {
    ImageMetadata m;
    addLegendMetadata(m, Mode::Emitter, {}, c, ranges, units, width, 120);
    return test::metadataValue(m, "fieldray:legend_ticks");
  };
  EXPECT_EQ(ticks(160), "[2000, 4000, 6000, 8000]");
  EXPECT_EQ(ticks(100), "[2000, 6000]");
}

TEST(Legend, DegenerateRangesStillGetDistinctOrderedTicks) {
  // ±1e308 (whose width overflows), 1e-300 … 1e300 on a log scale, a range a few ulps wide
  // far from 0: no tick, one, or duplicates before.
  const struct {
    double lo, hi;
    bool log;
  } cases[] = {{-1e308, 1e308, false},
               {-1.7e308, 1.7e308, false},
               {1e-300, 1e300, true},
               {1e-300, 1e300, false},
               {1e300, 1e300 * (1 + 1e-14), false},
               {-3e-320, 3e-320, false},
               {0, 1e-310, false},
               {5e-324, 1e308, true}};
  for (const auto& c : cases) {
    const std::vector<double> t = niceTicks(c.lo, c.hi, 4, c.log);
    if (t.size() < 2) {
      ADD_FAILURE() << c.lo << " … " << c.hi << ": " << t.size() << " ticks";
      continue;
    }
    for (std::size_t k = 0; k < t.size(); ++k) {
      EXPECT_TRUE(std::isfinite(t[k])) << c.lo << " … " << c.hi;
      const double slack = 1e-9 * (c.hi / 2 - c.lo / 2) * 2;  // a tick on an end may round past it
      EXPECT_GE(t[k], c.lo - slack) << c.lo << " … " << c.hi;
      EXPECT_LE(t[k], c.hi + slack) << c.lo << " … " << c.hi;
      if (k) EXPECT_GT(t[k], t[k - 1]) << c.lo << " … " << c.hi << ": in order, no duplicates";
    }
    EXPECT_LE(t.size(), 12u) << c.lo << " … " << c.hi;
  }
}

TEST(Legend, TicksAreInDataUnits) {
  ColorRanges ranges;
  ranges.hue = {0.2, 0.8};     // M: normalised peak density
  ranges.value = {1, 100};     // I
  ranges.saturation = {1, 2};  // D
  LegendUnits units;
  units.fieldLo = 10;
  units.fieldHi = 20;
  units.worldPerFitted = 50;
  const LegendScale m = legendScale(color({{"hue", "M"}}), ranges, units, 5);
  EXPECT_EQ(m.channel, "hue");
  // The bar runs over M = lo + ρ (hi − lo) = 12 … 18: round ticks 12, 13, …, 18, each at the bar
  // position of its value.
  ASSERT_EQ(m.ticks.size(), 7u);
  for (int k = 0; k < 7; ++k) {
    EXPECT_NEAR(m.ticks[k].first, k / 6.0, 1e-9);
    EXPECT_DOUBLE_EQ(m.ticks[k].second, 12 + k);
  }
  EXPECT_EQ(m.caption, "M: peak value (data units)");
  ranges.hue = {1, 2};
  const LegendScale d =
      legendScale(color({{"hue", {{"property", "D"}, {"invert", true}}}}), ranges, units, 3);
  // D = 50 … 100 world units, inverted: the bar's left end is the far end.
  EXPECT_NEAR(d.ticks.front().first, 0, 1e-9);
  EXPECT_DOUBLE_EQ(d.ticks.front().second, 100);
  EXPECT_DOUBLE_EQ(d.ticks.back().second, 60);  // 100, 80, 60: steps of 20
  EXPECT_NEAR(d.ticks.back().first, 0.8, 1e-9);
  EXPECT_EQ(d.caption, "D: distance of the peak (world units)");
  // Hue fixed: the legend explains what varies, here the value channel's I on a log scale.
  const LegendScale v = legendScale(
      color({{"hue", 30}, {"value", {{"property", "I"}, {"scale", "log"}}}}), ranges, units, 3);
  EXPECT_EQ(v.channel, "value");
  // Log ticks at data values: the decades 1, 10, 100, 10 at the bar's geometric middle; with
  // room for more, 2 and 5 times them.
  ASSERT_EQ(v.ticks.size(), 3u);
  EXPECT_DOUBLE_EQ(v.ticks[1].second, 10);
  EXPECT_NEAR(v.ticks[1].first, 0.5, 1e-9);
  const LegendScale fine = legendScale(
      color({{"hue", 30}, {"value", {{"property", "I"}, {"scale", "log"}}}}), ranges, units, 5);
  ASSERT_EQ(fine.ticks.size(), 7u);
  EXPECT_DOUBLE_EQ(fine.ticks[1].second, 2);
  EXPECT_NEAR(fine.ticks[1].first, std::log10(2) / 2, 1e-9);
  EXPECT_EQ(v.caption, "I: intensity, log scale");
  units.transfer = true;
  ranges.hue = {0.2, 0.8};
  EXPECT_NEAR(legendScale(color({{"hue", "M"}}), ranges, units, 3).ticks.back().second, 0.8, 1e-12);
  const LegendScale none =
      legendScale(color({{"hue", 30}, {"saturation", 0.5}, {"value", 1}}), ranges, units, 3);
  EXPECT_TRUE(none.ticks.empty());
}

TEST(Legend, IsDrawnBelowTheDataNeverOverIt) {
  PropertyImage img = ramp(64);
  img = PropertyImage(64, 48);
  for (std::size_t i = 0; i < img.pixelCount(); ++i) {
    img.M[i] = float(i % 64) / 63;
    img.D[i] = img.C[i] = 1 + float(i / 64) / 47;
    img.I[i] = img.A[i] = 0.5f;
  }
  ColorRanges plainRanges, legendRanges;
  const std::vector<float> plain =
      colorize(color({{"hue", "M"}}), Mode::Emitter, {}, img, plainRanges);
  const std::vector<float> withLegend =
      colorize(color({{"hue", "M"}, {"legend", true}}), Mode::Emitter, {}, img, legendRanges);
  ASSERT_EQ(withLegend.size(), plain.size() + 3 * 64 * std::size_t(legendRows(64, 48)));
  EXPECT_TRUE(std::equal(plain.begin(), plain.end(), withLegend.begin()));
  // The strip holds the bar: some saturated colour below the data.
  float maxRed = 0;
  for (std::size_t i = plain.size(); i < withLegend.size(); i += 3)
    maxRed = std::max(maxRed, withLegend[i]);
  EXPECT_GT(maxRed, 0.9f);
}

// The legend belongs to the colour image only (docs/design.md §3): an .exr keeps the camera's
// size in every channel, the PNG grows by the strip and says so, and both carry the ticks in
// data units as fieldray:legend_ticks.
TEST(Legend, TheExrKeepsTheCamerasSizeAndTheTicksAreInTheMetadata) {
  test::TempDir dir;
  const nlohmann::json scene = {
      {"field", {{"type", "charges"}, {"charges", {{{"position", {0, 0, 0}}}}}}},
      {"image", {{"width", 64}, {"height", 48}}},
      {"color", {{"hue", {{"property", "M"}, {"range", {0, 1}}}}, {"legend", true}}}};
  // In this process (as render does it): under LeakSanitizer a CLI process that drew text with
  // OpenImageIO sometimes loses LSan's exit-time tracer ("Tracer caught signal 11").
  const auto built = buildScene(parseScene(scene, dir.file("s.json")));
  writeRendered(renderImage(*built->data, built->view), {dir.file("a.exr"), dir.file("a.png")});
  ImageMetadata metadata;
  const PropertyImage props = readPropertyImage(dir.file("a.exr"), metadata);
  EXPECT_EQ(props.width, 64);
  EXPECT_EQ(props.height, 48);
  std::string ticks;
  for (const auto& [key, value] : metadata)
    if (key == "fieldray:legend_ticks") ticks = value;
  ASSERT_FALSE(ticks.empty()) << "no fieldray:legend_ticks";
  const nlohmann::json list = nlohmann::json::parse(ticks);
  ASSERT_TRUE(list.is_array());
  ASSERT_GE(list.size(), 3u);  // a 64-pixel image: at least 3 ticks
  for (const auto& v : list) EXPECT_TRUE(v.is_number());
  // M over the fixed range [0, 1] of a charges field in data units: round numbers, evenly
  // spaced (steps of 1, 2 or 5 times a power of ten).
  const double step = list[1].get<double>() - list[0].get<double>();
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
  EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 ||
              std::abs(mantissa - 5) < 1e-9)
      << step;
  for (std::size_t k = 1; k < list.size(); ++k)
    EXPECT_NEAR(list[k].get<double>() - list[k - 1].get<double>(), step, 1e-9 * step);
  EXPECT_NEAR(std::remainder(list[0].get<double>(), step), 0, 1e-9 * step);
  // The PNG is the colour image with the strip below, which its metadata counts.
  const std::string png = test::readText(dir.file("a.png"));
  const auto be32 = [&](std::size_t at) {
    return (unsigned(static_cast<unsigned char>(png[at])) << 24) |
           (unsigned(static_cast<unsigned char>(png[at + 1])) << 16) |
           (unsigned(static_cast<unsigned char>(png[at + 2])) << 8) |
           unsigned(static_cast<unsigned char>(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 64u);                                // IHDR width
  EXPECT_EQ(be32(20), unsigned(48 + legendRows(64, 48)));  // IHDR height
  EXPECT_NE(png.find("fieldray:legend_rows"), std::string::npos);
  EXPECT_NE(png.find("fieldray:legend_ticks"), std::string::npos);
}

}  // namespace
}  // namespace fieldray
