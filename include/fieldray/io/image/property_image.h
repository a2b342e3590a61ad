// Per-pixel float channels of the ray properties (docs/design.md §1), planar, row-major, y down:
// what an .exr holds (io/image/image_io.h reads and writes it) and what the colour phase maps
// (color/). The renderer's film turns into one (trace/film.h, propertiesFromFilm).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "fieldray/model/properties.h"

namespace fieldray {

/// The channel names of the drawn surfaces' composite, in the order the film and the .exr
/// hold them (the properties' are kPropertyChannels, model/properties.h).
inline constexpr const char* kSurfaceChannels[5] = {"surface.W", "surface.T", "surface.R",
                                                    "surface.G", "surface.B"};

/// The channel of an attribute's property (docs/design.md §1b): "name.peak" or "name.mean".
inline std::string attributeChannel(const std::string& name, bool mean) {
  return name + (mean ? ".mean" : ".peak");
}

/// The attribute whose name.peak channel `channel` is, or "" when it is no such channel.
inline std::string attributeOfPeakChannel(const std::string& channel) {
  const std::string suffix = ".peak";
  if (channel.size() <= suffix.size() ||
      channel.compare(channel.size() - suffix.size(), suffix.size(), suffix) != 0)
    return "";
  return channel.substr(0, channel.size() - suffix.size());
}

/// One attribute's two properties, planar like the rest.
struct AttributeChannels {
  std::string name;
  std::vector<float> peak, mean;
};

struct PropertyImage {
  int width = 0, height = 0;
  std::vector<float> M, D, I, C, A;
  /// Surfaces drawn over the field (empty when none): the composite colour of a pixel is
  /// (A > 0 ? field colour · surfaceW : background · surfaceT) + surface RGB, where surfaceW
  /// is the weight the surfaces leave the field's light, surfaceT their total transmittance
  /// and surfaceR/G/B their own premultiplied colour.
  std::vector<float> surfaceW, surfaceT, surfaceR, surfaceG, surfaceB;
  /// The attributes' properties (docs/design.md §1b), in the scene's order; empty when none.
  std::vector<AttributeChannels> attributes;

  PropertyImage() = default;
  PropertyImage(int w, int h)
      : width(w),
        height(h),
        M(std::size_t(w) * h),
        D(M.size()),
        I(M.size()),
        C(M.size()),
        A(M.size()) {}

  /// M, D, I, C, A in kProperties' order: the one list every loop over them uses.
  std::array<std::vector<float>*, kPropertyCount> properties() { return {&M, &D, &I, &C, &A}; }
  std::array<const std::vector<float>*, kPropertyCount> properties() const {
    return {&M, &D, &I, &C, &A};
  }
  /// The surfaces' channels in kSurfaceChannels' order.
  std::array<std::vector<float>*, 5> surfaces() {
    return {&surfaceW, &surfaceT, &surfaceR, &surfaceG, &surfaceB};
  }
  std::array<const std::vector<float>*, 5> surfaces() const {
    return {&surfaceW, &surfaceT, &surfaceR, &surfaceG, &surfaceB};
  }
  std::size_t pixelCount() const { return M.size(); }
  bool hasSurfaces() const { return !surfaceW.empty(); }
  void addSurfaceChannels() {
    surfaceW.assign(M.size(), 1);
    surfaceT.assign(M.size(), 1);
    surfaceR.assign(M.size(), 0);
    surfaceG.assign(M.size(), 0);
    surfaceB.assign(M.size(), 0);
  }
  /// The channel of an attribute property "name.peak" / "name.mean"; null when there is none.
  const std::vector<float>* attributeProperty(const std::string& property) const {
    for (const AttributeChannels& a : attributes) {
      if (property == attributeChannel(a.name, false)) return &a.peak;
      if (property == attributeChannel(a.name, true)) return &a.mean;
    }
    return nullptr;
  }
  const std::vector<float>& channel(Property p) const { return *properties()[std::size_t(p)]; }
};

}  // namespace fieldray
