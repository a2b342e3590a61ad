// The automatic look (docs/design.md §3): the colour mapping of a scene without a colour
// block and of a quick look, chosen from the rendered properties so that the first picture is
// one a user keeps, and resolved into a plain colour block (fixed ranges, a fixed exponent) that
// is written to the image's metadata, so the picture can be reproduced and edited.
//
//  - hue ← M over its 1st–99th percentile of the covered pixels (A > 0), log when the peaks
//    span three decades. A field of one sign (a density, a scan, a pressure) goes through the
//    sequential, perceptual `inferno` from 0.3 of the way up (purple, not black, so thin
//    parts stay visible) to its bright yellow: luminance rises with the peak, so hot spots are
//    the brightest part of the picture, as the paper means them to stay visible. A field of
//    both signs (seismic amplitudes, a velocity component) goes through Moreland's diverging
//    cool-warm map, bright at both ends (ParaView's default). Cool-warm for every field left
//    dense smoke and proteins dim: its warm end is dark red (luminance 0.17), so contrast was
//    0.05–0.14 where the quick-look bar asks 0.25;
//  - saturation ← C, the centroid's depth, over its 1st–99th percentile, from full (near) to
//    half (far): a depth cue like the paper's S ← D, but C is continuous from pixel to pixel
//    where the peak's depth D jumps (D paints hard-edged patches on real data);
//  - value ← I from 0 (no light) to its 99.5th percentile, with the exponent that puts the
//    median covered pixel at half brightness (at most lifting, never below 1/4): histogram
//    normalisation, so thin smoke is not black and the brightest 0.5 % clip.
//
// Keys the scene gives are kept; only the others are chosen.
#pragma once

#include "fieldray/color/color_desc.h"
#include "fieldray/color/colorize.h"
#include "fieldray/io/image/property_image.h"

namespace fieldray {

/// `color` itself when its look is the paper's, else the look chosen for `image` with every
/// channel given (parsing colorToJson() of the result gives it back). `units` says what ρ
/// stands for: raw values of both signs choose the diverging map.
ColorDesc resolveLook(const ColorDesc& color, const PropertyImage& image, const LegendUnits& units);

/// Whether ρ stands for raw values of both signs (not a transfer function's output).
bool signedField(const LegendUnits& units);

}  // namespace fieldray
