// `fieldray._core`: the compiled half of the Python module (docs/design.md §10). The pure
// Python package `fieldray` (src/python/fieldray/__init__.py) wraps it: it turns dicts into
// JSON text and keyword arguments into merge patches, so this file sees only strings, numbers
// and numpy buffers. Loaded data and views split as in the CLI (scene/scene_data.h,
// scene/view.h): a Scene loads once and renders every call from that load, reloading only when
// an override changes a data-bearing key. The GIL is released while loading and rendering;
// the threads are TBB's.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>
#include <variant>

#include "fieldray/io/volume/field_loaders.h"
#include "fieldray/io/volume/memory_field.h"
#include "fieldray/scene/scene_parse.h"
#include "fieldray/scene/view.h"
#include "fieldray/session/session.h"
#include "fieldray/trace/render.h"
#include "fieldray/util/error.h"
#include "rendered.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace fieldray::python {
namespace {

/// Scenes from dicts and arrays are named like this in errors ("<scene>: model.tau: …"); a
/// name in angle brackets is never taken for a missing file.
constexpr const char* kDictScene = "<scene>";
constexpr const char* kArrayFile = "<numpy array>";
constexpr const char* kMeshFile = "<mesh arrays>";

nlohmann::json parseJsonText(const std::string& text, const std::string& what) {
  checkJsonNesting(text, what);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(what, "", std::string("invalid JSON: ") + e.what());
  }
}

/// A field handed over in memory, kept unfitted so that every load fits a copy (copies of a
/// grid share its borrowed samples). Sparse grids are never handed over, so Field itself,
/// which may hold a VDB tree, is not needed here.

/// Thrown out of a render when Python has a pending KeyboardInterrupt (or another signal's
/// exception); the binding re-raises it once the GIL is back.
struct PythonInterrupted {};

/// A progress callback that, on the thread that started the render (which runs tiles too),
/// takes the GIL at most every 20 ms and runs Python's signal handlers: Ctrl-C (a notebook's
/// "interrupt kernel") stops the render within a ray (the callback runs after every ray)
/// instead of when it returns.
ProgressFn interruptible() {
  const std::thread::id caller = std::this_thread::get_id();
  auto last =
      std::make_shared<std::chrono::steady_clock::time_point>(std::chrono::steady_clock::now());
  return [caller, last](double) {
    if (std::this_thread::get_id() != caller) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - *last < std::chrono::milliseconds(20)) return;
    *last = now;
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) throw PythonInterrupted{};
  };
}

/// A scene: its JSON, and the data loaded from it (or the field handed over in memory).
/// A scene for Python: a Session (docs/design.md §5b) and the GIL-free render of its views.
class SceneHandle {
 public:
  explicit SceneHandle(std::unique_ptr<Session> session) : session_(std::move(session)) {
    session_->parse(session_->scene());  // validate now: errors belong to the constructor
  }

  /// Loads the scene's data now (its errors belong to the constructor, a missing file
  /// included) and returns the load's warnings; renders reuse it.
  std::vector<std::string> load() {
    std::vector<std::string> warnings;
    session_->data(session_->parse(session_->scene()), &warnings);
    return warnings;
  }

  /// What the Scene's repr says of the loaded field.
  struct Description {
    std::string kind, size, name, units;
    double lo = 0, hi = 0;
  };
  Description describe() {
    const auto data = session_->data(session_->parse(session_->scene()));
    Description d;
    const auto box = [](const auto& lattice) {
      const Vec3d n = lattice.extentMax - lattice.extentMin;
      return std::to_string(long(std::lround(n.x()))) + "x" +
             std::to_string(long(std::lround(n.y()))) + "x" +
             std::to_string(long(std::lround(n.z())));
    };
    if (const auto* grid = std::get_if<GridField>(&data->field)) {
      d.kind = "grid";
      d.size = std::to_string(grid->samples.nx()) + "x" + std::to_string(grid->samples.ny()) +
               "x" + std::to_string(grid->samples.nz());
    } else if (const auto* sparse = std::get_if<SparseGridField>(&data->field)) {
      d.kind = "sparse grid";
      d.size = box(*sparse) + " voxels";
    } else if (const auto* mesh = std::get_if<TetMeshField>(&data->field)) {
      d.kind = "tet mesh";
      d.size = std::to_string(mesh->mesh.nodes.size()) + " nodes, " +
               std::to_string(mesh->mesh.tets.size()) + " tets";
    } else if (const auto* charges = std::get_if<ChargesField>(&data->field)) {
      d.kind = "charges";
      d.size = std::to_string(charges->charges.size()) + " charges";
    }
    d.name = data->info.name;
    d.units = data->info.units;
    const ValueRange r = data->valueRange();
    d.lo = r.lo, d.hi = r.hi;
    return d;
  }

  const nlohmann::json& scene() const { return session_->scene(); }
  const std::string& file() const { return session_->file(); }
  std::uintptr_t samplesAddress() const {
    const GridField* grid = givenGrid();
    return grid ? std::uintptr_t(grid->samples.data()) : 0;
  }
  bool samplesBorrowed() const {
    const GridField* grid = givenGrid();
    return grid && grid->samples.borrowed();
  }

  nlohmann::json withOverrides(const std::string& patchText,
                               const std::vector<std::string>& assignments) const {
    return session_->withOverrides(parseJsonText(patchText, file()), assignments);
  }

  std::shared_ptr<Rendered> render(const nlohmann::json& json, std::vector<std::string>& warnings) {
    const SceneDesc desc = session_->parse(json);
    Rendering rendering = session_->render(desc, interruptible());
    warnings = std::move(rendering.warnings);
    auto image = std::make_shared<RenderedImage>(std::move(rendering.image));
    return std::make_shared<Rendered>(std::move(image), json, file(), desc.mode);
  }

 private:
  const GridField* givenGrid() const {
    const Field* given = session_->givenField();
    return given ? std::get_if<GridField>(given) : nullptr;
  }
  std::unique_ptr<Session> session_;
};

std::shared_ptr<const void> holdPython(py::object object) {
  return std::shared_ptr<const void>(new py::object(std::move(object)), [](const void* p) {
    py::gil_scoped_acquire gil;
    delete static_cast<const py::object*>(p);
  });
}

nlohmann::json sceneOf(const std::string& text, const std::string& file) {
  return text.empty() ? nlohmann::json::object() : parseJsonText(text, file);
}

std::string sceneFileIn(const std::string& folder) {
  return folder.empty() ? kDictScene : (fs::path(folder) / kDictScene).string();
}

/// Copies the view keys of a `field` block given with arrays (range, transfer) into the field
/// block the arrays make; any other key is an error, since the arrays are the field.
void addFieldViewKeys(const nlohmann::json& given, nlohmann::json& field, const char* file) {
  if (given.is_null()) return;
  if (!given.is_object())
    throw InputError(file, "field",
                     "expected an object such as {\"range\": [lo, hi]}, got " + given.dump());
  for (const auto& [key, value] : given.items()) {
    bool viewKey = false;
    for (const char* name : kFieldViewKeys) viewKey |= key == name;
    if (!viewKey)
      throw InputError(file, "field." + key,
                       "the arrays are the field; give only field.range or field.transfer");
    field[key] = value;
  }
}

/// The raw-file description of an array's samples, so that the scene as rendered says what
/// `a.astype("<f4").tofile(...)` in x-fastest order would give `fieldray render`.
nlohmann::json arrayFieldBlock(const nlohmann::json& given, int nx, int ny, int nz,
                               const Vec3d& spacing, const Vec3d& origin) {
  nlohmann::json field = {{"type", "raw"},
                          {"file", kArrayFile},
                          {"dims", {nx, ny, nz}},
                          {"dtype", "float32"},
                          {"spacing", {spacing.x(), spacing.y(), spacing.z()}},
                          {"origin", {origin.x(), origin.y(), origin.z()}}};
  addFieldViewKeys(given, field, kArrayFile);
  return field;
}

/// One numpy array as float32 samples in x-fastest order: the array itself when it already is
/// that (borrowed), else numpy's one converted copy. `jsonPath` names it in errors.
py::array_t<float> floatSamples(py::array array, bool xyz, const std::string& jsonPath) {
  if (array.ndim() != 3)
    throw InputError(kArrayFile, jsonPath,
                     "expected a 3-D array, got " + std::to_string(array.ndim()) + "-D");
  const char kind = array.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw InputError(
        kArrayFile, jsonPath,
        std::string("expected a real dtype (float, int, uint), got kind '") + kind + "'");
  // The shape against the limits before numpy converts anything: a broadcast view of one
  // value can stand for a 1200³ copy (6.9 GB) that would be made only to be refused.
  double count = 1;
  for (int a = 0; a < 3; ++a) {
    if (array.shape(a) > (1 << 20))
      throw InputError(kArrayFile, jsonPath, "an axis longer than 2^20 samples");
    count *= double(array.shape(a));
  }
  checkGridSamples(count, kArrayFile, jsonPath.empty() ? "field" : jsonPath);
  // numpy's own conversion to float32 in x-fastest order: a no-op (same buffer) when the
  // array already is that, else one converted copy.
  py::object converted =
      xyz ? py::object(py::array_t<float, py::array::f_style | py::array::forcecast>::ensure(array))
          : py::object(
                py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array));
  if (!converted) {  // numpy could not make the copy (ensure() clears its error)
    char text[96];
    std::snprintf(text, sizeof text, "numpy cannot make the float32 copy of %.0f samples", count);
    PyErr_SetString(PyExc_MemoryError, text);
    throw py::error_already_set();
  }
  return py::reinterpret_borrow<py::array_t<float>>(converted);
}

SceneHandle* sceneFromArray(py::array array, const std::string& axes, std::array<double, 3> h,
                            std::array<double, 3> o, const std::string& sceneText,
                            const std::string& folder, py::dict attributeArrays) {
  if (axes != "xyz" && axes != "zyx")
    throw InputError(kArrayFile, "axes",
                     "axes must be \"xyz\" (a[x, y, z]) or \"zyx\" (a[z, y, x])");
  const bool xyz = axes == "xyz";
  py::array_t<float> samples = floatSamples(array, xyz, "");
  auto dim = [&](int axis) { return int(samples.shape(xyz ? axis : 2 - axis)); };
  const int nx = dim(0), ny = dim(1), nz = dim(2);
  const Vec3d spacing(h[0], h[1], h[2]), origin(o[0], o[1], o[2]);
  nlohmann::json scene = sceneOf(sceneText, kArrayFile);
  if (!scene.is_object()) throw InputError(kArrayFile, "", "the scene is a JSON object");
  scene["field"] =
      arrayFieldBlock(scene.value("field", nlohmann::json()), nx, ny, nz, spacing, origin);
  const std::string file = sceneFileIn(folder);
  FieldDesc desc;
  desc.file = kArrayFile;
  const float* data = samples.data();
  GridField field =
      gridFieldFromMemory(nx, ny, nz, data, holdPython(samples), spacing, origin, desc);
  // Attributes on the density's lattice (docs/design.md §1b), described as raw files too.
  std::vector<Field> attributes;
  for (const auto& [key, value] : attributeArrays) {
    const std::string name = py::str(key);
    const std::string path = "field.attributes." + name;
    py::array_t<float> values = floatSamples(py::array::ensure(value), xyz, path);
    if (!values) throw py::error_already_set();
    for (int a = 0; a < 3; ++a)
      if (values.shape(a) != samples.shape(a))
        throw InputError(kArrayFile, path,
                         "an attribute array has the density array's shape (" +
                             std::to_string(samples.shape(0)) + ", " +
                             std::to_string(samples.shape(1)) + ", " +
                             std::to_string(samples.shape(2)) + ")");
    nlohmann::json block = arrayFieldBlock(nlohmann::json(), nx, ny, nz, spacing, origin);
    block["file"] = "<numpy array " + name + ">";
    scene["field"]["attributes"][name] = block;
    FieldDesc attributeDesc;
    attributeDesc.file = kArrayFile;
    attributeDesc.path = path;
    attributes.push_back(Field(gridFieldFromMemory(nx, ny, nz, values.data(), holdPython(values),
                                                   spacing, origin, attributeDesc)));
  }
  // Parsed once here, so that a bad attribute name fails at the call that gave it.
  parseScene(scene, file);
  return new SceneHandle(
      Session::fromField(std::move(scene), file, Field(std::move(field)), std::move(attributes)));
}

SceneHandle* sceneFromMesh(py::array_t<double, py::array::c_style | py::array::forcecast> points,
                           py::array tetsGiven,
                           py::array_t<double, py::array::c_style | py::array::forcecast> values,
                           const std::string& sceneText, const std::string& folder,
                           py::dict attributeArrays) {
  if (points.ndim() != 2 || points.shape(1) != 3)
    throw InputError(kMeshFile, "points", "expected an (N, 3) array of node coordinates");
  // Node indices are integers: a float array would be truncated without a word.
  const char kind = tetsGiven.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw py::type_error(std::string("tets: expected integer node indices, got dtype kind '") +
                         kind + "'");
  const auto tets =
      py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(tetsGiven);
  if (!tets) throw py::error_already_set();
  if (tets.ndim() != 2 || tets.shape(1) != 4)
    throw InputError(kMeshFile, "tets", "expected an (M, 4) array of node indices");
  if (values.ndim() != 1 || values.shape(0) != points.shape(0))
    throw InputError(kMeshFile, "values",
                     "expected one value per node (" + std::to_string(points.shape(0)) + ")");
  nlohmann::json scene = sceneOf(sceneText, kMeshFile);
  if (!scene.is_object()) throw InputError(kMeshFile, "", "the scene is a JSON object");
  nlohmann::json given = scene.value("field", nlohmann::json());
  nlohmann::json field = {{"type", "mesh"}, {"file", kMeshFile}};
  addFieldViewKeys(given, field, kMeshFile);
  // Attributes: one more value per node each, on the same mesh (docs/design.md §1b).
  std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>> attributeValues;
  for (const auto& [key, value] : attributeArrays) {
    const std::string name = py::str(key);
    auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!values) throw py::error_already_set();
    if (values.ndim() != 1 || values.shape(0) != points.shape(0))
      throw InputError(kMeshFile, "field.attributes." + name,
                       "expected one value per node (" + std::to_string(points.shape(0)) + ")");
    field["attributes"][name] = {{"array", name}};
    attributeValues.push_back(values);
  }
  scene["field"] = field;
  const std::string file = sceneFileIn(folder);
  parseScene(scene, file);  // a bad attribute name fails here
  FieldDesc desc;
  desc.file = kMeshFile;
  std::vector<Field> attributes;
  TetMeshField mesh = [&] {
    py::gil_scoped_release release;
    for (const auto& a : attributeValues)
      attributes.push_back(
          Field(tetMeshFieldFromMemory(points.data(), std::size_t(points.shape(0)), tets.data(),
                                       std::size_t(tets.shape(0)), a.data(), desc)));
    return tetMeshFieldFromMemory(points.data(), std::size_t(points.shape(0)), tets.data(),
                                  std::size_t(tets.shape(0)), values.data(), desc);
  }();
  return new SceneHandle(
      Session::fromField(std::move(scene), file, Field(std::move(mesh)), std::move(attributes)));
}

/// InputError → FileNotFoundError when it names a file that does not exist, else ValueError;
/// the message is the CLI's line without "fieldray: error: ".
void translateInputError(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const InputError& e) {
    std::error_code ec;
    const bool missing = !e.file().empty() && e.file().front() != '<' &&
                         e.file().find("/<") == std::string::npos && !fs::exists(e.file(), ec);
    PyErr_SetString(missing ? PyExc_FileNotFoundError : PyExc_ValueError, e.what());
  }
}

}  // namespace
}  // namespace fieldray::python

PYBIND11_MODULE(_core, m) {
  using namespace fieldray;
  using namespace fieldray::python;
  m.doc() = "fieldray's compiled core; use the `fieldray` package, not this module.";
  m.attr("__version__") = FIELDRAY_VERSION;
  py::register_exception_translator(&translateInputError);

  py::class_<SceneHandle>(m, "SceneHandle")
      .def_static(
          "from_file", [](const std::string& path) { return new SceneHandle(Session::open(path)); },
          py::call_guard<py::gil_scoped_release>())
      .def_static(
          "from_json",
          [](const std::string& text, const std::string& folder) {
            const std::string file = sceneFileIn(folder);
            return new SceneHandle(Session::fromJson(parseJsonText(text, file), file));
          },
          py::call_guard<py::gil_scoped_release>())
      .def_static("from_array", &sceneFromArray)
      .def_static("from_mesh", &sceneFromMesh)
      .def("scene_json", [](const SceneHandle& s) { return s.scene().dump(); })
      .def("file", &SceneHandle::file)
      .def("render",
           [](SceneHandle& s, const std::string& patch, const std::vector<std::string>& sets) {
             std::vector<std::string> warnings;
             std::shared_ptr<Rendered> out;
             try {
               py::gil_scoped_release release;
               out = s.render(s.withOverrides(patch, sets), warnings);
             } catch (const PythonInterrupted&) {
               throw py::error_already_set();  // the KeyboardInterrupt PyErr_CheckSignals set
             }
             return py::make_tuple(out, warnings);
           })
      .def("load", &SceneHandle::load, py::call_guard<py::gil_scoped_release>())
      .def("describe",
           [](SceneHandle& s) {
             const SceneHandle::Description d = s.describe();
             py::dict out;
             out["kind"] = d.kind, out["size"] = d.size, out["name"] = d.name;
             out["units"] = d.units, out["lo"] = d.lo, out["hi"] = d.hi;
             return out;
           })
      .def("samples_address", &SceneHandle::samplesAddress)
      .def("samples_borrowed", &SceneHandle::samplesBorrowed);

  bindRendered(m);
}
