// Named colour maps: tables of RGB knots, evenly spaced over [0, 1], sampled
// linearly between knots. "hsv" is the paper's hue ramp (the default, color_map.h); the others
// are written from their published definitions (src/color/named_maps.cpp cites each), not tuned
// by hand: the perceptually uniform viridis, magma, inferno and cividis, Google's turbo,
// Moreland's diverging cool-warm, linear grey, and blackbody: the emission colour of a black
// body from 1000 K (x = 0) to 10000 K (x = 1), linear in kelvin, so a hue range of
// [1000, 10000] gives a temperature in kelvin its own colour.
#pragma once

#include <optional>
#include <string>

namespace fieldray {

enum class NamedMap { Hsv, Viridis, Magma, Inferno, Cividis, Turbo, Coolwarm, Grey, Blackbody };
constexpr int kNamedMapCount = int(NamedMap::Blackbody) + 1;

/// The scene file's names, in enum order ("hsv", "viridis", …).
const char* namedMapName(NamedMap map);
std::optional<NamedMap> namedMapFromName(const std::string& name);
/// Whether a map's lightness rises from one end to the other (viridis, magma, inferno,
/// cividis, grey, blackbody), unlike the diverging cool-warm and the hue ramps hsv and turbo.
bool isSequential(NamedMap map);
/// "hsv, viridis, …" for error messages.
std::string namedMapList();

/// A map's table (not for Hsv): `count` knots of RGB in [0, 1], knot i at x = i/(count − 1).
struct MapTable {
  const float (*rgb)[3];
  int count;
};
MapTable mapTable(NamedMap map);

/// The colour of a table map at x (clamped to [0, 1]), linear between knots.
void sampleNamedMap(NamedMap map, double x, float rgb[3]);

}  // namespace fieldray
