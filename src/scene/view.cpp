#include "fieldray/scene/view.h"

#include <cmath>

#include "fieldray/color/colorize.h"
#include "fieldray/trace/camera.h"
#include "fieldray/trace/film.h"
#include "fieldray/trace/render.h"
#include "fieldray/trace/tile_integrator.h"
#include "fieldray/util/error.h"

namespace fieldray {

namespace {

/// Embree traces in single precision and asserts that every ray's origin is below ~1.8e19:
/// a camera much farther from the data than the data is large (an eye at 1e19, an
/// orthographic height of 1e300) would abort the process, and long before that it resolves
/// nothing of the data. Such cameras are bad input.
constexpr double kMaxCameraReach = 1e6;  ///< in extent diagonals from the extent's centre

void checkTraceable(const CameraDesc& camera, const Vec3d& lo, const Vec3d& hi,
                    const std::string& file) {
  const double diagonal = (hi - lo).length();
  const double reach = kMaxCameraReach * diagonal;
  if (!((camera.eye - 0.5 * (lo + hi)).length() <= reach))
    throw InputError(file, "camera.eye",
                     "the eye is more than 1e6 extent diagonals (" + std::to_string(reach) +
                         " fitted units) from the data: nothing of it could be resolved");
  if (camera.projection == Projection::Orthographic && !(camera.height <= reach))
    throw InputError(file, "camera.height",
                     "an orthographic height over 1e6 extent diagonals (" + std::to_string(reach) +
                         " fitted units) resolves nothing of the data");
}

/// The tighter of two bounds of one axis (each look bounds two axes).
void tighten(double& lo, double& hi, double lookLo, double lookHi) {
  lo = std::max(lo, lookLo);
  hi = std::min(hi, lookHi);
}

}  // namespace

std::array<View, 3> visibilityLooks(const View& view, const Vec3d& lo, const Vec3d& hi) {
  const Vec3d centre = 0.5 * (lo + hi), size = hi - lo;
  // No finer than the image itself: the three looks cost at most about one render of it (a
  // 4 × 4 fuzz render, a viewer's bounded request stay bounded).
  const int n = std::clamp(int(std::sqrt(double(view.image.width) * view.image.height / 3)), 4,
                           kVisibilityLookSize);
  std::array<View, 3> looks;
  for (int a = 0; a < 3; ++a) {
    // Looking down −a with up along axis u: the image's x runs along axis r (camera.cpp).
    const int r = (a + 1) % 3, u = (a + 2) % 3;
    View& look = looks[a];
    look = view;
    look.image = {n, n};
    look.camera = CameraDesc{};
    look.camera.given = true;
    look.camera.projection = Projection::Orthographic;
    look.camera.target = look.camera.eye = centre;
    look.camera.eye[a] += 2 * size.length() + 1;
    look.camera.up = Vec3d(0, 0, 0);
    look.camera.up[u] = 1;
    const double side = std::max(size[r], size[u]);
    look.camera.height = side > 0 ? side : 1;
  }
  return looks;
}

void boxFromLooks(const std::array<View, 3>& looks, const std::array<std::vector<float>, 3>& A,
                  Vec3d& lo, Vec3d& hi) {
  constexpr double kVisible = 0.05;  ///< of the largest A of a look
  Vec3d boxLo = lo, boxHi = hi;
  for (int a = 0; a < 3; ++a) {
    const int r = (a + 1) % 3, u = (a + 2) % 3, n = looks[a].image.width;
    const float most = *std::max_element(A[a].begin(), A[a].end());
    if (!(most > 0)) return;  // nothing visible: keep the extent
    const Vec3d& centre = looks[a].camera.target;
    const double pixel = looks[a].camera.height / n;
    double rLo = HUGE_VAL, rHi = -HUGE_VAL, uLo = HUGE_VAL, uHi = -HUGE_VAL;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        if (!(A[a][std::size_t(y) * n + x] >= kVisible * most)) continue;
        const double pr = centre[r] + (x + 0.5 - 0.5 * n) * pixel;
        const double pu = centre[u] - (y + 0.5 - 0.5 * n) * pixel;
        rLo = std::min(rLo, pr - pixel), rHi = std::max(rHi, pr + pixel);
        uLo = std::min(uLo, pu - pixel), uHi = std::max(uHi, pu + pixel);
      }
    tighten(boxLo[r], boxHi[r], rLo, rHi);
    tighten(boxLo[u], boxHi[u], uLo, uHi);
  }
  for (int a = 0; a < 3; ++a)
    if (!(boxHi[a] > boxLo[a])) return;  // the looks disagree (a clipped sliver): keep the extent
  lo = boxLo, hi = boxHi;
}

void visibleBox(const SceneData& data, const View& view, Vec3d& lo, Vec3d& hi,
                const ProgressFn& progress) {
  const std::array<View, 3> looks = visibilityLooks(view, lo, hi);
  const auto integrator = makeEmitterIntegrator();
  const ProgressFn atStart = [&](double) {
    if (progress) progress(0);
  };
  std::array<std::vector<float>, 3> A;
  for (int a = 0; a < 3; ++a) A[a] = renderFilm(data, looks[a], *integrator, atStart).take("A");
  boxFromLooks(looks, A, lo, hi);
}

View makeView(const SceneData& data, const SceneDesc& desc, const VisibleBoxFn& visible) {
  View view;
  view.image = desc.image;
  view.model = desc.model;
  view.step = std::visit([&](const auto& f) { return f.latticeStep(desc.model.step); }, data.field);
  view.normalization =
      !desc.field.transfer.empty()
          ? Normalization::transfer(desc.field.transfer)
          : Normalization::over(desc.field.range ? *desc.field.range : data.valueRange());
  view.phase = PhaseFunction(desc.model.phase, desc.lights, desc.model.ambient);
  view.lights = desc.lights;
  view.mode = desc.mode;
  view.threshold = desc.threshold;
  view.slices = desc.slices;
  view.xray = desc.xray;
  view.color = desc.color;
  view.sceneJson = desc.source.dump();
  std::vector<std::string> attributes;
  for (const AttributeField& a : data.attributes) attributes.push_back(a.name);
  checkAttributeChannels(desc.color, attributes, desc.file, "the field's attributes");
  if (!data.attributes.empty() && desc.mode == Mode::Threshold)
    view.warnings.push_back(desc.file +
                            ": field.attributes: the attributes are properties of the emitter's "
                            "rays (a.peak, a.mean); mode \"threshold\" does not trace them");

  if (desc.mode == Mode::Threshold) {
    // A threshold the field never crosses draws nothing: say so rather than leave a black image.
    // A VDB's range is its active values'; the field also takes the background between them
    // and the extent's edge (0 for fog volumes and for level sets read as fog).
    ValueRange r = data.valueRange();
    if (desc.field.type == FieldDesc::Type::Vdb) r = {std::min(r.lo, 0.0), std::max(r.hi, 0.0)};
    const ThresholdDesc& t = desc.threshold;
    const bool none =
        t.window ? !(t.lo < r.hi && t.hi > r.lo) : !(t.value > r.lo && t.value < r.hi);
    if (none)
      view.warnings.push_back(
          desc.file + ": threshold: " +
          (t.window ? "the window [" + numberText(t.lo) + ", " + numberText(t.hi) + "]"
                    : "the value " + numberText(t.value)) +
          " is not crossed by the field's values, which span [" + numberText(r.lo) + ", " +
          numberText(r.hi) + "] as read: the image is empty" +
          (desc.field.type == FieldDesc::Type::Vdb
               ? " (a level-set VDB is read as fog, 0 outside to 1 inside: try 0.5)"
               : ""));
  }

  const Vec3d &flo = data.extentMin, &fhi = data.extentMax;
  // Clip planes are given in the field's world; the fit is a uniform scale plus a shift.
  for (std::size_t i = 0; i < desc.clips.size(); ++i) {
    const ClipDesc& c = desc.clips[i];
    view.clips.push_back(
        {c.space == Space::Data ? data.fittedFromWorld.apply(c.point) : c.point, c.normal});
    bool keepsSome = false;  // a corner of the extent's box survives the plane
    for (int k = 0; k < 8; ++k) {
      const Vec3d corner(k & 1 ? fhi.x() : flo.x(), k & 2 ? fhi.y() : flo.y(),
                         k & 4 ? fhi.z() : flo.z());
      keepsSome |= unclipped({view.clips.back()}, corner);
    }
    if (!keepsSome)
      view.warnings.push_back(
          desc.file + ": clip[" + std::to_string(i) +
          "]: the plane removes the whole extent (its point is in " +
          (c.space == Space::Data ? "the field's data coordinates" : "the fitted world") + ")");
  }

  CameraDesc request = desc.camera;
  if (!request.given && !request.upGiven && desc.field.type == FieldDesc::Type::Segy) {
    // A seismic cube's k axis is time or depth: down, as every seismic viewer shows it.
    request.up = Vec3d(0, 0, -1);
    request.upGiven = true;
  }
  view.framedLo = flo;
  view.framedHi = fhi;
  if (!request.given) {
    Vec3d &lo = view.framedLo, &hi = view.framedHi;
    // The emitter's modes frame what they show; a surface or a plane may lie anywhere.
    if (request.boxGiven) {
      lo = request.boxLo;
      hi = request.boxHi;
    } else if (!request.frameExtent && (desc.mode == Mode::Emitter || desc.mode == Mode::Xray)) {
      visible ? visible(view, lo, hi) : visibleBox(data, view, lo, hi);
    }
    view.camera = framingCamera(lo, hi, request, desc.image.width, desc.image.height);
  } else {
    view.camera = request;
  }
  if (desc.orbitDegrees != 0) {
    // Rodrigues' rotation about the animation axis through the target.
    const Vec3d k = desc.animation.axis;
    const double a = desc.orbitDegrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
    auto rotate = [&](const Vec3d& v) { return v * c + k.cross(v) * s + k * (k.dot(v) * (1 - c)); };
    view.camera.eye = view.camera.target + rotate(view.camera.eye - view.camera.target);
    view.camera.up = rotate(view.camera.up);
  }

  checkTraceable(view.camera, flo, fhi, desc.file);

  if (desc.mode == Mode::Slice) {
    for (const SlicePlane& p : desc.slices.planes) {
      FittedPlane plane;
      if (p.axis >= 0) {
        plane.point = 0.5 * (flo + fhi);
        plane.point[p.axis] = flo[p.axis] + p.at * (fhi[p.axis] - flo[p.axis]);
        plane.normal = Vec3d(0, 0, 0);
        plane.normal[p.axis] = 1;
      } else {
        plane = {data.fittedFromWorld.apply(p.point), p.normal};
      }
      view.slicePlanes.push_back(plane);
      // With the emitter, S loses the eye's side of every plane: the field shows behind them.
      if (desc.slices.emitter) {
        const double side = (view.camera.eye - plane.point).dot(plane.normal);
        view.clips.push_back({plane.point, side >= 0 ? plane.normal : -plane.normal});
      }
    }
  }
  return view;
}

std::unique_ptr<Scene> buildScene(const SceneDesc& desc) {
  auto scene = std::make_unique<Scene>();
  scene->data = loadSceneData(desc);
  scene->view = makeView(*scene->data, desc);
  return scene;
}

}  // namespace fieldray
