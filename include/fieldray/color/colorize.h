// The colour phase of a property image, shared by every render and by `fieldray color`:
// resolve the ranges, map (the emitter's HSV, or the x-ray's grey), draw the optional legend,
// and describe it in metadata, so both produce identical pixels for the same mapping.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "fieldray/color/color_desc.h"
#include "fieldray/color/color_map.h"
#include "fieldray/io/image/image_io.h"
#include "fieldray/model/mode_desc.h"
#include "fieldray/util/number_text.h"

namespace fieldray {

/// What the legend needs to label a property in data units: M as the field's raw value,
/// D and C in the data's world units (docs/design.md §2), I and A as they are.
struct LegendUnits {
  double fieldLo = 0, fieldHi = 1;    ///< the raw values that ρ = 0 and ρ = 1 stand for
  bool transfer = false;              ///< ρ is a transfer function of v: M is labelled as ρ
  double worldPerFitted = 1;          ///< data world length of one fitted unit (1 / fit scale)
  std::string fieldName, fieldUnits;  ///< what the field is (FieldInfo): the caption of M
};

/// The colour image of a property image under a mode (emitter HSV, or x-ray grey) and colour
/// block (an automatic look resolved first, auto_look.h, into `used`); `ranges` receives the
/// ranges used. With `color.legend` the image gets legendRows() more rows below the data,
/// holding the legend (never drawn over the data).
std::vector<float> colorize(const ColorDesc& color, Mode mode, const XrayDesc& xray,
                            const PropertyImage& properties, ColorRanges& ranges,
                            const LegendUnits& units = {}, ColorDesc* used = nullptr);

/// Throws InputError(file, "color.hue" …) when a channel is driven by an attribute property
/// (docs/design.md §1b) that none of `attributes` (attribute names) gives; `whose` names them
/// in the message ("the field's attributes", "this image's attribute channels").
void checkAttributeChannels(const ColorDesc& color, const std::vector<std::string>& attributes,
                            const std::string& file, const std::string& whose);

/// The scene, the colour block used (`fieldray:color`, a resolved look spelled out) and the
/// colour ranges used, as image metadata.
void addColorMetadata(ImageMetadata& metadata, const std::string& sceneJson, const ColorDesc& used,
                      const ColorRanges& ranges);

/// What the legend shows: the channel it explains ("hue", "value", "saturation"; empty when
/// every channel is constant), ticks at bar positions f ∈ [0, 1] with the property's value
/// there in data units (LegendUnits), and a caption naming the property and its unit.
struct LegendScale {
  std::string channel, caption;
  std::vector<std::pair<double, double>> ticks;
};

/// With `color.legend`: the legend's tick values in data units as `fieldray:legend_ticks`, a
/// JSON list of numbers (docs/design.md §3), for an image `width` pixels wide (the emitter's
/// legend, or the x-ray's).
void addLegendMetadata(ImageMetadata& metadata, Mode mode, const XrayDesc& xray,
                       const ColorDesc& color, const ColorRanges& ranges, const LegendUnits& units,
                       int width, int height);
/// `fieldray:legend_ticks` of any legend's scale.
void addLegendTicks(ImageMetadata& metadata, const LegendScale& scale);

/// The rows of the legend strip below an image of this size.
int legendRows(int width, int height);

/// DejaVu Sans when installed, else "" (OpenImageIO's default font search).
std::string labelFont();

/// A legend tick's label, as the viewer's colour.js writes it: three significant digits,
/// plain from 0.001 to 10⁴ (2000, 0.0125), else mantissa and exponent (1.23e5, -4e-7).
std::string tickLabel(double v);

/// "lo hi" with numberText's digits (util/number_text.h), for image metadata.
std::string rangeText(double lo, double hi);

/// Round tick values inside [lo, hi]: about `count` steps of 1, 2 or 5 times a power of ten
/// (Heckbert's nice numbers); on a log scale over a decade or more, the decades (with 2× and
/// 5× when fewer than three).
std::vector<double> niceTicks(double lo, double hi, int count, bool logScale);

LegendScale legendScale(const ColorDesc& color, const ColorRanges& ranges, const LegendUnits& units,
                        int ticks);

/// The number of ticks a legend aims for on an image `width` pixels wide.
int legendTickCount(int width);

/// Ticks at nice numbers in [lo, hi], at bar positions linear from lo (f = 0) to hi (f = 1).
LegendScale linearLegendScale(double lo, double hi, int ticks, const std::string& caption);

/// The x-ray's legend: its grey from 0 to 1 (transmittance, or opacity when inverted).
LegendScale xrayLegendScale(const XrayDesc& xray, int ticks);

/// The colour a legend's bar shows at f ∈ [0, 1].
using LegendBarFn = std::function<void(double f, float rgb[3])>;

/// Any mode's legend strip: legendRows() rows of `background` added below the width × height
/// image in `rgb`, holding the bar (`bar` at every f; none: the caption alone), the scale's
/// ticks and labels, and its caption. Ticks whose labels would touch are thinned to every
/// other one first, in `scale` (what fieldray:legend_ticks then records).
void drawLegendStrip(std::vector<float>& rgb, int width, int height, const Vec3d& background,
                     LegendScale& scale, const LegendBarFn& bar);

/// Draws the legend into the strip of legendRows() rows below the width × height image in
/// `rgb`: a bar of the colours the varying channel takes (the hue channel, or the value or
/// saturation channel when hue is constant), ticks labelled in data units and a caption
/// (labels when a font is found).
void drawLegend(std::vector<float>& rgb, int width, int height, const ColorDesc& color,
                const ColorRanges& ranges, const LegendUnits& units);

}  // namespace fieldray
