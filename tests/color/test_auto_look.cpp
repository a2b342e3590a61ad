// The automatic look (color/auto_look.h, docs/design.md §3): what it chooses, checked against
// property images written by the test, and that its written choice reproduces the picture.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "color_util.h"
#include "fieldray/color/auto_look.h"
#include "fieldray/color/colorize.h"
#include "fieldray/scene/json_reader.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/util/error.h"

namespace fieldray {
namespace {

using json = nlohmann::json;

using test::color;

/// What ρ stands for: a field of one sign (a density), or of both (seismic amplitudes).
LegendUnits oneSigned() { return LegendUnits{}; }
LegendUnits bothSigns() {
  LegendUnits u;
  u.fieldLo = -3, u.fieldHi = 5;
  return u;
}

/// 100 × 1 pixels: M = k/100, I = (k/100)^4 (thin for most), C two plateaus, D jumping.
PropertyImage ramp() {
  PropertyImage p(100, 1);
  for (int k = 0; k < 100; ++k) {
    p.M[k] = float(k / 100.0);
    p.I[k] = float(std::pow(k / 100.0, 4));
    p.C[k] = float(1 + k / 100.0);
    p.D[k] = float(k % 2 ? 3 : 1);  // the peak's depth flips between neighbours
    p.A[k] = k == 0 ? 0 : 0.5f;     // pixel 0 is a miss
  }
  return p;
}

TEST(AutoLook, ASceneWithoutAColourBlockChoosesFromTheProperties) {
  const SceneDesc desc = parseScene(
      json::parse(
          R"({"field": {"type": "charges", "charges": [{"position": [0, 0, 0], "charge": 1}], "box": [[-1, -1, -1], [1, 1, 1]]}})"),
      "s.json");
  ASSERT_EQ(desc.color.look, ColorDesc::Look::Auto);
  const ColorDesc c = resolveLook(desc.color, ramp(), oneSigned());
  // Hue: M over its 1st..99th percentile of the 99 covered pixels (nearest rank), through the
  // sequential inferno from a quarter of the way up, for a field of one sign.
  EXPECT_EQ(c.hue.property, Property::M);
  EXPECT_NEAR(c.hue.range.lo, 0.02, 1e-6);
  EXPECT_NEAR(c.hue.range.hi, 0.98, 1e-6);
  EXPECT_FALSE(c.hue.logScale);
  EXPECT_EQ(c.map, NamedMap::Inferno);
  EXPECT_EQ(c.hue.to.lo, 0.3);
  EXPECT_EQ(c.hue.to.hi, 1);
  // A field of both signs gets the diverging cool-warm over its whole length; a transfer
  // function's output (labelled as ρ) is of one sign whatever the raw values.
  const ColorDesc signedLook = resolveLook(desc.color, ramp(), bothSigns());
  EXPECT_EQ(signedLook.map, NamedMap::Coolwarm);
  EXPECT_EQ(signedLook.hue.to.lo, 0);
  // … symmetric about the raw 0 (M = 3/8 for raw −3 … 5), so its neutral grey means 0.
  EXPECT_NEAR(signedLook.hue.range.hi, c.hue.range.hi, 1e-6);
  EXPECT_NEAR(signedLook.hue.range.lo, 0.75 - c.hue.range.hi, 1e-6);
  LegendUnits transfer = bothSigns();
  transfer.transfer = true;
  EXPECT_EQ(resolveLook(desc.color, ramp(), transfer).map, NamedMap::Inferno);
  // Saturation from the centroid, which varies smoothly, never from the jumping D.
  EXPECT_EQ(c.saturation.property, Property::C);
  EXPECT_EQ(c.saturation.to.hi, 0.5);
  // Value: 0 to the 99.5th percentile of I; the exponent puts the median of the pixels that
  // show (I ≥ 5 % of that) at one half: (k/100)^4 ≥ 0.05 · 0.99^4 for k = 47 … 99, whose
  // median (nearest rank, 53 values) is k = 73. Not the faint floor's k = 50 of all pixels.
  EXPECT_EQ(c.value.property, Property::I);
  EXPECT_EQ(c.value.range.lo, 0);
  const double hi = std::pow(0.99, 4), median = std::pow(0.73, 4) / hi;
  EXPECT_NEAR(c.value.range.hi, hi, 1e-6);
  EXPECT_NEAR(c.value.exponent, std::round(100 * std::log(0.5) / std::log(median)) / 100, 1e-12);
  EXPECT_NEAR(shapedValue(c.value, median), 0.5, 0.01);
}

TEST(AutoLook, ItsWrittenChoiceReproducesThePicture) {
  const PropertyImage p = ramp();
  ColorRanges autoRanges, writtenRanges;
  ColorDesc used;
  const auto chosen = colorize(color("auto"), Mode::Emitter, {}, p, autoRanges, {}, &used);
  const ColorDesc written = color(colorToJson(used));
  const auto again = colorize(written, Mode::Emitter, {}, p, writtenRanges);
  EXPECT_EQ(chosen, again);
  // Whatever the field's sign: the written block names its map and hue range.
  const auto signedChosen =
      colorize(color("auto"), Mode::Emitter, {}, p, autoRanges, bothSigns(), &used);
  EXPECT_EQ(colorize(color(colorToJson(used)), Mode::Emitter, {}, p, writtenRanges, oneSigned()),
            signedChosen);
  // And the saturation never jumps between neighbours as S ← D does in the paper's look.
  ColorRanges paperRanges;
  const auto paper = colorize(color("paper"), Mode::Emitter, {}, p, paperRanges);
  auto maxJump = [&](const std::vector<float>& rgb) {
    double worst = 0, last = -1;
    for (int k = 1; k < 100; ++k) {
      const float* q = &rgb[3 * k];
      const double mx = std::max({q[0], q[1], q[2]}), mn = std::min({q[0], q[1], q[2]});
      const double s = mx > 0 ? (mx - mn) / mx : 0;
      if (last >= 0) worst = std::max(worst, std::abs(s - last));
      last = s;
    }
    return worst;
  };
  EXPECT_GT(maxJump(paper), 0.9);
  EXPECT_LT(maxJump(chosen), 0.1);
}

TEST(AutoLook, GivenKeysAreKeptAndThePaperLookIsOneNameAway) {
  const ColorDesc c =
      resolveLook(color({{"look", "auto"}, {"map", "magma"}, {"value", "A"}}), ramp(), bothSigns());
  EXPECT_EQ(c.map, NamedMap::Magma);  // a given map wins over the field's sign
  EXPECT_EQ(c.hue.to.lo, 0.3);        // and, sequential, starts above its black
  EXPECT_EQ(
      resolveLook(color({{"look", "auto"}, {"map", "coolwarm"}}), ramp(), oneSigned()).hue.to.lo,
      0);
  EXPECT_EQ(c.value.property, Property::A);
  EXPECT_EQ(c.value.rangeMode, ChannelDesc::RangeMode::Image);
  EXPECT_EQ(c.saturation.property, Property::C);  // chosen
  // "paper", and an object block without "look", are the paper's mapping exactly.
  for (const ColorDesc& paper : {color("paper"), color(json::object())}) {
    const ColorDesc r = resolveLook(paper, ramp(), oneSigned());
    EXPECT_EQ(r.hue.property, Property::M);
    EXPECT_EQ(r.saturation.property, Property::D);
    EXPECT_EQ(r.value.property, Property::I);
    EXPECT_EQ(r.map, NamedMap::Hsv);
    EXPECT_EQ(r.value.rangeMode, ChannelDesc::RangeMode::Image);
  }
}

TEST(AutoLook, PeaksOverDecadesGetALogHueAndAFlatPeakTheMapsMiddle) {
  PropertyImage p = ramp();
  for (int k = 0; k < 100; ++k) p.M[k] = float(std::pow(10.0, -6 + 6 * k / 99.0));
  EXPECT_TRUE(resolveLook(color("auto"), p, oneSigned()).hue.logScale);
  for (float& m : p.M) m = 0.7f;
  // The flat peak normalises to the middle of the hue's stretch: inferno's 0.65 for a field
  // of one sign; cool-warm's grey for one of both at zero, which stays grey whatever the
  // saturation.
  const ColorDesc sequential = resolveLook(color("auto"), p, oneSigned());
  EXPECT_EQ(sequential.hue.range.lo, 0.7f - 1);  // 0.7 is x̂ = 1/2
  EXPECT_NEAR(shapedValue(sequential.hue, 0.5), 0.65, 1e-12);
  for (float& m : p.M) m = 0.375f;  // a raw 0 of −3 … 5: both ends of the range meet there
  const ColorDesc flat = resolveLook(color("auto"), p, bothSigns());
  ColorRanges ranges;
  const auto rgb = colorize(flat, Mode::Emitter, {}, p, ranges, bothSigns());
  float middle[3];
  sampleNamedMap(NamedMap::Coolwarm, 0.5, middle);
  const double v = shapedValue(flat.value, p.I[50] / flat.value.range.hi);
  EXPECT_NEAR(rgb[3 * 50 + 0], v * middle[0], 1e-3);
}

TEST(AutoLook, ALogHueStartsWhereTheShownPixelsDo) {
  // Smoke's shape: a faint fringe (A far under 5 % of the top) with peaks down to 1e-6
  // around shown pixels whose peaks span 0.03 … 0.8. The log hue starts at the shown ones'
  // 1st percentile, not the fringe's, so the plume's decades fill the map.
  PropertyImage p(200, 1);
  for (int k = 0; k < 200; ++k) {
    const bool shown = k >= 100;
    p.M[k] = float(shown ? 0.03 * std::pow(0.8 / 0.03, (k - 100) / 99.0)
                         : std::pow(10.0, -6 + 4 * k / 99.0));
    p.I[k] = p.A[k] = shown ? 0.5f : 0.001f;
    p.C[k] = 1, p.D[k] = 1;
  }
  const ColorDesc c = resolveLook(color("auto"), p, oneSigned());
  EXPECT_TRUE(c.hue.logScale);
  EXPECT_NEAR(c.hue.range.lo, p.M[101], 1e-7);  // the 1st percentile of the 100 shown: k = 1
  EXPECT_NEAR(c.hue.range.hi, p.M[197], 1e-7);  // the 99th of all 200 covered
  // Shown peaks within a decade: a linear hue over them.
  for (int k = 100; k < 200; ++k) p.M[k] = float(0.3 + 0.5 * (k - 100) / 99.0);
  const ColorDesc linear = resolveLook(color("auto"), p, oneSigned());
  EXPECT_FALSE(linear.hue.logScale);
  EXPECT_NEAR(linear.hue.range.lo, p.M[101], 1e-7);
}

TEST(AutoLook, ASignedFieldIsCentredAtZero) {
  // Both signs (raw −3 … 5, so a raw 0 is M = 3/8): the diverging map's neutral is at 0, the
  // range symmetric about it.
  PropertyImage p = ramp();
  for (int k = 1; k < 100; ++k) p.M[k] = float(0.4 + 0.5 * k / 99.0);
  const ColorDesc signedLook = resolveLook(color("auto"), p, bothSigns());
  EXPECT_EQ(signedLook.map, NamedMap::Coolwarm);
  EXPECT_NEAR(0.5 * (signedLook.hue.range.lo + signedLook.hue.range.hi), 0.375, 1e-6);
  EXPECT_NEAR(signedLook.hue.range.hi, 0.9, 0.01);
  EXPECT_FALSE(signedLook.hue.logScale);
}

TEST(AutoLook, AColourRangeNoVisibleValueReachesIsReported) {
  PropertyImage p = ramp();  // M 0.01 … 0.99 where covered
  ColorDesc c = color("paper");
  c.hue.rangeMode = ChannelDesc::RangeMode::Fixed;
  c.hue.range = {10, 20};  // kelvin on a field of 0 … 1
  ColorRanges ranges;
  colorize(c, Mode::Emitter, {}, p, ranges);
  const auto warnings = flatChannelWarnings(c, ranges, p);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("color.hue"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("below"), std::string::npos) << warnings[0];
  c.hue.range = {0.5, 20};  // some values reach it: nothing to say
  colorize(c, Mode::Emitter, {}, p, ranges);
  EXPECT_TRUE(flatChannelWarnings(c, ranges, p).empty());
}

TEST(AutoLook, BadLooksAndShapesAreRefused) {
  EXPECT_THROW(color("pretty"), InputError);
  EXPECT_THROW(color({{"look", 1}}), InputError);
  EXPECT_THROW(color({{"value", {{"property", "I"}, {"exponent", 0}}}}), InputError);
  EXPECT_THROW(color({{"value", {{"property", "I"}, {"to", {0.8, 0.2}}}}}), InputError);
  EXPECT_THROW(color({{"value", {{"property", "I"}, {"to", {0, 2}}}}}), InputError);
}

}  // namespace
}  // namespace fieldray
