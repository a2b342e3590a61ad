#include "rendered.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "fieldray/io/image/image_io.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/session/recolor.h"
#include "fieldray/util/error.h"

namespace py = pybind11;

namespace fieldray::python {
namespace {

/// A read-only numpy view of `values` that keeps `owner` alive.
template <class T>
py::array viewOf(std::shared_ptr<const void> owner, const T* values,
                 std::vector<py::ssize_t> shape) {
  auto* held = new std::shared_ptr<const void>(std::move(owner));
  py::capsule base(held, [](void* p) { delete static_cast<std::shared_ptr<const void>*>(p); });
  py::array_t<T> array(shape, values, base);
  array.attr("setflags")(py::arg("write") = false);
  return std::move(array);
}

}  // namespace

Rendered::Rendered(std::shared_ptr<const RenderedImage> image, nlohmann::json scene,
                   std::string file, Mode mode)
    : image_(std::move(image)),
      rgb_(image_, &image_->rgb),
      metadata_(image_->metadata),
      scene_(std::move(scene)),
      file_(std::move(file)),
      mode_(mode) {}

std::shared_ptr<Rendered> Rendered::read(const std::string& path) {
  SavedProperties saved = readSavedProperties(path);
  ColoredImage colored =
      fieldray::recolor(saved.properties, saved.scene, path, std::move(saved.kept));
  auto image = std::make_shared<RenderedImage>();
  image->width = saved.properties.width;
  image->height = saved.properties.height;
  image->rgb = std::move(colored.rgb);
  image->metadata = std::move(colored.metadata);
  for (const NamedChannel& c : propertyChannels(saved.properties))
    image->channels.emplace_back(c.name, *c.values);
  const Mode mode = parseScene(saved.scene, path).mode;
  return std::make_shared<Rendered>(std::move(image), std::move(saved.scene), path, mode);
}

std::vector<std::string> Rendered::channelNames() const {
  std::vector<std::string> names;
  for (const auto& channel : image_->channels) names.push_back(channel.first);
  return names;
}

py::array Rendered::channel(const std::string& name) const {
  const std::vector<float>* values = findChannel(*image_, name);
  if (!values)
    throw py::key_error("no channel \"" + name + "\" in this " + modeName(mode_) + " image");
  return viewOf(image_, values->data(), {height(), width()});
}

py::array Rendered::rgb() const { return viewOf(rgb_, rgb_->data(), {colorRows(), width(), 3}); }

py::array Rendered::rgb8() const {
  auto bytes = std::make_shared<const std::vector<unsigned char>>(toEightBit(*rgb_));
  return viewOf(bytes, bytes->data(), {colorRows(), width(), 3});
}

py::bytes Rendered::png() const {
  const std::vector<unsigned char> file = encodePng(width(), colorRows(), *rgb_);
  return py::bytes(reinterpret_cast<const char*>(file.data()), file.size());
}

std::shared_ptr<Rendered> Rendered::recolor(const std::string& colorPatch) const {
  checkJsonNesting(colorPatch, file_);
  nlohmann::json patch;
  try {
    patch = nlohmann::json::parse(colorPatch);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file_, "color", std::string("invalid JSON: ") + e.what());
  }
  nlohmann::json scene = scene_;
  if (!scene.contains("color") || !scene["color"].is_object())
    scene["color"] = nlohmann::json::object();
  scene["color"].merge_patch(patch);
  ColoredImage colored;
  {
    py::gil_scoped_release release;
    colored = fieldray::recolor(propertiesOfImage(*image_, file_), scene, file_,
                                colorIndependentMetadata(metadata_));
  }
  auto out = std::make_shared<Rendered>(*this);
  out->rgb_ = std::make_shared<const std::vector<float>>(std::move(colored.rgb));
  out->metadata_ = std::move(colored.metadata);
  out->scene_ = std::move(scene);
  return out;
}

void Rendered::save(const std::vector<std::string>& paths) const {
  // An unknown extension is a wrong argument (ValueError), not a missing file.
  for (const std::string& path : paths)
    if (!isOutputFormat(path))
      throw py::value_error(path + ": the format follows the extension: .exr, .png, .tif or .jpg");
  std::vector<NamedChannel> channels;
  for (const auto& [name, values] : image_->channels) channels.push_back({name, &values});
  py::gil_scoped_release release;
  writeImages(paths, width(), height(), *rgb_, channels, metadata_);
}

void bindRendered(py::module_& m) {
  py::class_<Rendered, std::shared_ptr<Rendered>>(m, "Rendered")
      .def_static("read", &Rendered::read, py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("width", &Rendered::width)
      .def_property_readonly("height", &Rendered::height)
      .def_property_readonly("mode", [](const Rendered& r) { return modeName(r.mode()); })
      .def_property_readonly("channel_names", &Rendered::channelNames)
      .def_property_readonly("scene_json", [](const Rendered& r) { return r.scene().dump(); })
      .def_property_readonly("metadata", &Rendered::metadata)
      .def("channel", &Rendered::channel)
      .def("rgb", &Rendered::rgb)
      .def("rgb8", &Rendered::rgb8)
      .def("png", &Rendered::png)
      .def("recolor", &Rendered::recolor)
      .def("save", &Rendered::save);
}

}  // namespace fieldray::python
