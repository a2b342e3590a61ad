// `fieldray._core.Rendered`: one rendered (or read back) image as the Python module hands it
// out (docs/design.md §10). The float channels stay in the C++ image and numpy views them
// without a copy (read-only: many views may share one image); recolouring makes a new
// Rendered that shares the channels and owns only its new colour.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "fieldray/scene/scene_desc.h"
#include "fieldray/trace/render.h"

namespace fieldray::python {

class Rendered {
 public:
  Rendered(std::shared_ptr<const RenderedImage> image, nlohmann::json scene, std::string file,
           Mode mode);
  /// A property image written by a render (`.exr`), coloured as its scene says.
  static std::shared_ptr<Rendered> read(const std::string& path);

  int width() const { return image_->width; }
  int height() const { return image_->height; }
  /// Rows of the colour image: height(), plus the legend's when it has one.
  int colorRows() const { return int(rgb_->size() / (3 * std::size_t(width()))); }
  Mode mode() const { return mode_; }
  const nlohmann::json& scene() const { return scene_; }
  const ImageMetadata& metadata() const { return metadata_; }
  std::vector<std::string> channelNames() const;
  pybind11::array channel(const std::string& name) const;
  pybind11::array rgb() const;   ///< float32 (colorRows, width, 3)
  pybind11::array rgb8() const;  ///< uint8, as the 8-bit image files hold it
  pybind11::bytes png() const;
  /// The same properties under the colour block patched with `colorPatch` (JSON merge patch).
  std::shared_ptr<Rendered> recolor(const std::string& colorPatch) const;
  void save(const std::vector<std::string>& paths) const;

 private:
  std::shared_ptr<const RenderedImage> image_;  ///< channels and the traced colour
  std::shared_ptr<const std::vector<float>> rgb_;
  ImageMetadata metadata_;
  nlohmann::json scene_;
  std::string file_;
  Mode mode_;
};

void bindRendered(pybind11::module_& m);

}  // namespace fieldray::python
