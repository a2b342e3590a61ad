// The automatic look (docs/design.md §3): the colour mapping of a scene without a colour
// block and of a quick look, chosen from the rendered properties so that the first picture is
// one a user keeps, and resolved into a plain colour block (fixed ranges, a fixed exponent) that
// is written to the image's metadata, so the picture can be reproduced and edited.
//
//  - hue ← M over its 1st–99th percentile of the covered pixels (A > 0), log when the peaks
//    span three decades, through Moreland's cool-warm map: perceptual, and bright at both
//    ends, so thin and dense parts both stay visible (ParaView's default for the same reason);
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
#include "fieldray/io/image/property_image.h"

namespace fieldray {

/// `color` itself when its look is the paper's, else the look chosen for `image` with every
/// channel given (parsing colorToJson() of the result gives it back).
ColorDesc resolveLook(const ColorDesc& color, const PropertyImage& image);

}  // namespace fieldray
