// The ray properties of docs/design.md §1 as one table. Every list of them is driven from it:
// the film's and the .exr's channels (io/image/property_image.h), the scene's `property` names
// (scene/parse_view.cpp), the legend's captions and units (color/colorize.cpp), the viewer's
// menus and captions (its /api/info `properties`), and the integrator's output into the film
// (trace/emitter_integrator.cpp). A new property is a row here, its member of PropertySet
// (model/integrator.h, with its sum) and of PropertyImage (io/image/property_image.h).
#pragma once

#include <array>
#include <cstddef>
#include <iterator>

#include "fieldray/model/integrator.h"
#include "fieldray/model/model_desc.h"

namespace fieldray {

/// What a property's values are in; the legend shows them in the data's units.
enum class PropertyUnit {
  Density,  ///< ρ in [0, 1]: the field's units through field.range (not under a transfer function)
  Length,   ///< fitted-world distance along the ray: data world units through the fit
  Plain,    ///< a number of its own (intensity, opacity)
};

struct PropertyInfo {
  Property property;
  const char* name;           ///< the channel's and the scene's name ("M")
  const char* caption;        ///< the legend's words ("distance of the peak")
  const char* label;          ///< the viewer's menu ("D peak depth")
  PropertyUnit unit;
  double PropertySet::*value;  ///< where the integrator leaves it
};

inline constexpr PropertyInfo kProperties[] = {
    {Property::M, "M", "peak", "M peak", PropertyUnit::Density, &PropertySet::M},
    {Property::D, "D", "distance of the peak", "D peak depth", PropertyUnit::Length,
     &PropertySet::D},
    {Property::I, "I", "intensity", "I intensity", PropertyUnit::Plain, &PropertySet::I},
    {Property::C, "C", "centroid distance", "C centroid", PropertyUnit::Length, &PropertySet::C},
    {Property::A, "A", "opacity", "A opacity", PropertyUnit::Plain, &PropertySet::A},
};
inline constexpr std::size_t kPropertyCount = std::size(kProperties);

/// The row of `p` (rows are in the enum's order).
constexpr const PropertyInfo& propertyInfo(Property p) { return kProperties[std::size_t(p)]; }

constexpr bool rowsInEnumOrder() {
  for (std::size_t i = 0; i < kPropertyCount; ++i)
    if (std::size_t(kProperties[i].property) != i) return false;
  return true;
}
static_assert(rowsInEnumOrder(), "kProperties lists the properties in Property's order");

/// The channel names, in the table's order.
inline constexpr std::array<const char*, kPropertyCount> kPropertyChannels = [] {
  std::array<const char*, kPropertyCount> names{};
  for (std::size_t i = 0; i < kPropertyCount; ++i) names[i] = kProperties[i].name;
  return names;
}();

}  // namespace fieldray
