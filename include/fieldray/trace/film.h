// The film every integrator writes: planar float channels, each named (M, D, I, C, A for the
// emitter; Z, A, N.x… for the threshold surface; slice.V… for cross-sections), plus an
// interleaved RGB plane for integrators that shade their own colour. Row-major, y down.
// Tiles write disjoint pixels, so the film needs no locking.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "fieldray/io/image/property_image.h"

namespace fieldray {

class Film {
 public:
  Film(int width, int height) : width_(width), height_(height) {}

  int width() const { return width_; }
  int height() const { return height_; }
  std::size_t pixelCount() const { return std::size_t(width_) * height_; }

  /// Adds channel `name`, every pixel `fill`; std::logic_error if it exists.
  std::vector<float>& add(const std::string& name, float fill = 0);
  /// Adds every channel of `channels` (name, fill) as add() does, filled on every core: a new
  /// channel's cost is the first touch of its pages, and the channels are independent.
  void add(const std::vector<std::pair<std::string, float>>& channels);
  bool has(const std::string& name) const { return find(name) != nullptr; }
  /// The channels' names, in the order they were added.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& channel : channels_) out.push_back(channel.first);
    return out;
  }
  /// The channel `name`; std::logic_error if the film has none.
  std::vector<float>& operator[](const std::string& name);
  const std::vector<float>& operator[](const std::string& name) const;
  /// Moves channel `name` out of the film (it stays, empty).
  std::vector<float> take(const std::string& name) { return std::move((*this)[name]); }

  /// Interleaved RGB (3 per pixel); sized by an integrator that shades, else empty.
  std::vector<float> rgb;

 private:
  const std::vector<float>* find(const std::string& name) const;

  int width_, height_;
  std::vector<std::pair<std::string, std::vector<float>>> channels_;
};

/// The emitter's channels (M, D, I, C, A, surface.W/T/R/G/B when present, and every
/// attribute's name.peak and name.mean) moved out of a film.
PropertyImage propertiesFromFilm(Film& film);

}  // namespace fieldray
