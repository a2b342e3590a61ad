#include "fieldray/scene/view.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "fieldray/color/colorize.h"
#include "fieldray/scene/scene_parse.h"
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
                     "the eye is more than 1e6 extent diagonals (" + numberText(reach) +
                         " fitted units) from the data: nothing of it could be resolved");
  if (camera.projection == Projection::Orthographic && !(camera.height <= reach))
    throw InputError(file, "camera.height",
                     "an orthographic height over 1e6 extent diagonals (" + numberText(reach) +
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
        if (!(A[a][std::size_t(y) * n + x] >= kVisibleShare * most)) continue;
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

std::vector<float> renderOpacity(const SceneData& data, const View& look,
                                 const ProgressFn& progress) {
  const ProgressFn atStart = [&](double) {
    if (progress) progress(0);
  };
  const auto integrator =
      look.mode == Mode::Threshold ? makeTileIntegrator(look) : makeEmitterIntegrator();
  return renderFilm(data, look, *integrator, atStart).take("A");
}

void visibleBox(const View& view, Vec3d& lo, Vec3d& hi, const OpacityFn& opacity) {
  const std::array<View, 3> looks = visibilityLooks(view, lo, hi);
  std::array<std::vector<float>, 3> A;
  for (int a = 0; a < 3; ++a) A[a] = opacity(looks[a]);
  boxFromLooks(looks, A, lo, hi);
}

namespace {

/// Where a preview's emitter shows, in the frame's units: the centre (cx, cy) and the half
/// sizes (hx, hy) of the visible pixels' box, the whole frame being [−1, 1]²; and whether a
/// visible pixel lies on the frame's edge (the silhouette may go on beyond it).
struct Silhouette {
  bool any = false, clipped = false;
  double cx = 0, cy = 0, hx = 0, hy = 0;
};

Silhouette silhouetteOf(const std::vector<float>& A, int width, int height) {
  Silhouette s;
  const float most = A.empty() ? 0 : *std::max_element(A.begin(), A.end());
  if (!(most > 0)) return s;
  int x0 = width, x1 = -1, y0 = height, y1 = -1;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (A[std::size_t(y) * width + x] >= kVisibleShare * most) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  s.any = true;
  s.clipped = x0 == 0 || y0 == 0 || x1 == width - 1 || y1 == height - 1;
  // Pixel edges in the frame's units: x right, y up.
  const double left = 2.0 * x0 / width - 1, right = 2.0 * (x1 + 1) / width - 1;
  const double top = 1 - 2.0 * y0 / height, bottom = 1 - 2.0 * (y1 + 1) / height;
  s.cx = 0.5 * (left + right), s.hx = 0.5 * (right - left);
  s.cy = 0.5 * (top + bottom), s.hy = 0.5 * (top - bottom);
  return s;
}

}  // namespace

CameraDesc fitSilhouette(const View& view, const CameraDesc& framed, const OpacityFn& opacity) {
  View preview = view;
  const double scale =
      std::min(1.0, double(kSilhouettePreviewSize) / std::max(view.image.width, view.image.height));
  preview.image = {std::max(4, int(std::lround(view.image.width * scale))),
                   std::max(4, int(std::lround(view.image.height * scale)))};
  preview.color.legend = false;
  CameraDesc kept = framed, camera = framed;
  for (int pass = 0; pass < 3; ++pass) {
    preview.camera = camera;
    const Silhouette s = silhouetteOf(opacity(preview), preview.image.width, preview.image.height);
    if (!s.any) return kept;
    if (!s.clipped) kept = camera;  // every pass's camera that shows it whole is a candidate
    // The silhouette's larger side to kSilhouetteFill of the frame; at most 4× closer a pass.
    const double grow = std::clamp(kSilhouetteFill / std::max(s.hx, s.hy), 0.5, 4.0);
    if (!s.clipped && std::abs(grow - 1) < 0.03 && std::abs(s.cx) < 0.02 && std::abs(s.cy) < 0.02)
      break;
    const Camera placed(camera, preview.image.width, preview.image.height);
    const double distance = (camera.target - camera.eye).length();
    // The silhouette's centre on the target's plane (perspective: the frame's half sizes at one
    // unit ahead of the eye, times the distance).
    const double reach = camera.projection == Projection::Orthographic ? 1 : distance;
    const Vec3d centre = camera.target + placed.right() * (s.cx * placed.halfWidth() * reach) +
                         placed.up() * (s.cy * placed.halfHeight() * reach);
    CameraDesc next = camera;
    next.target = centre;
    if (camera.projection == Projection::Orthographic) {
      next.eye = centre - placed.forward() * distance;
      next.height = camera.height / grow;
    } else {
      next.eye = centre - placed.forward() * (distance / grow);
    }
    camera = next;
  }
  // The last camera may not have been previewed: keep it only once a preview shows it whole.
  preview.camera = camera;
  if (camera.eye != kept.eye || camera.height != kept.height) {
    const Silhouette s = silhouetteOf(opacity(preview), preview.image.width, preview.image.height);
    if (s.any && !s.clipped) kept = camera;
  }
  return kept;
}

namespace {

/// An image of about `image`'s pixels whose aspect is the framed box's as the framing camera
/// sees it (its corners' spread across and up the view), within 3:1 either way; a box within
/// 5:4 of square keeps the image as it is.
ImageDesc imageShapedTo(const Vec3d& lo, const Vec3d& hi, const CameraDesc& request,
                        const ImageDesc& image, WorldFrame frame) {
  const CameraDesc square = framingCamera(lo, hi, request, 64, 64, frame);
  const Vec3d forward = (square.target - square.eye).unitSafe();
  const Vec3d right = forward.cross(square.up).unitSafe(), up = right.cross(forward);
  double across = 0, upward = 0;
  for (int k = 0; k < 8; ++k) {
    const Vec3d corner(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
    const Vec3d q = corner - square.target;
    across = std::max(across, std::abs(q.dot(right)));
    upward = std::max(upward, std::abs(q.dot(up)));
  }
  if (!(across > 0 && upward > 0)) return image;
  const double aspect = std::clamp(across / upward, 1.0 / 3, 3.0);
  if (aspect > 0.8 && aspect < 1.25) return image;
  const double pixels = double(image.width) * image.height;
  ImageDesc shaped = image;
  shaped.width = std::clamp(int(std::lround(std::sqrt(pixels * aspect))), 1, 16384);
  shaped.height = std::clamp(int(std::lround(std::sqrt(pixels / aspect))), 1, 16384);
  return shaped;
}

}  // namespace

namespace {

/// A ray across the extent takes up to its diagonal over the step in samples; with empty
/// space skipped (a VDB's active spans), up to the voxels it crosses times the samples in
/// each, the voxel's longest side over the step. Spacings far apart (1e-5 along one axis, 1e4
/// along another: a damaged header, or a `--spacing` typo) make the step, a fraction of the
/// smallest side, so fine that a 24² render ran for minutes: refused, with the reason, rather
/// than bounded by changing the step, which the scene format defines (docs/design.md §1).
void checkSamplesPerRay(const SceneData& data, double step, const SceneDesc& desc) {
  const double diagonal = (data.extentMax - data.extentMin).length();
  double shortest = 0, longest = 0;  // the voxel's sides, for a lattice
  bool skipsEmpty = false;
  std::visit(
      [&](const auto& field) {
        using F = std::decay_t<decltype(field)>;
        if constexpr (std::is_same_v<F, GridField> || std::is_same_v<F, SparseGridField>) {
          shortest = HUGE_VAL;
          for (int a = 0; a < 3; ++a) {
            Vec3d axis(0, 0, 0);
            axis[a] = 1;
            const double side = field.worldFromIndex.applyLinear(axis).length();
            shortest = std::min(shortest, side), longest = std::max(longest, side);
          }
          skipsEmpty = field.activeSpans != nullptr;
        }
      },
      data.field);
  std::ostringstream why;
  why << std::setprecision(3);
  if (skipsEmpty) {
    const double perVoxel = longest / step;
    if (perVoxel <= kMaxSamplesPerVoxel) return;
    why << "a ray through one voxel would take up to " << perVoxel << " samples (the most is "
        << kMaxSamplesPerVoxel << "): the step, model.step " << desc.model.step
        << " of the voxel's shortest side, is " << step / longest << " of its longest";
  } else {
    const double samples = diagonal / step;
    if (samples <= kMaxSamplesPerRay) return;
    why << "a ray across the field would take " << samples << " samples (the most is "
        << std::setprecision(8) << kMaxSamplesPerRay << std::setprecision(3)
        << "): the step, model.step " << desc.model.step << " of the smallest voxel side, is "
        << step / diagonal << " of the extent's diagonal";
  }
  if (longest > 0)
    why << ", as the voxel's longest side is " << longest / shortest << " times its shortest";
  why << " (raise model.step, or give field.spacing)";
  throw InputError(desc.file, "model.step", why.str());
}

}  // namespace

View makeView(const SceneData& data, const SceneDesc& desc, const OpacityFn& givenOpacity) {
  const OpacityFn opacity =
      givenOpacity ? givenOpacity : [&data](const View& look) { return renderOpacity(data, look); };
  View view;
  view.image = desc.image;
  view.model = desc.model;
  view.step = std::visit([&](const auto& f) { return f.latticeStep(desc.model.step); }, data.field);
  checkSamplesPerRay(data, view.step, desc);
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

  const CameraDesc& request = desc.camera;
  if (!request.given && isAnatomicalView(request.view) && !isAnatomical(data.info.frame))
    throw InputError(desc.file, "camera.view",
                     std::string("\"") + kCameraViewNames[int(request.view)] +
                         "\" needs data in a patient frame (LPS or RAS); this field's frame is " +
                         worldFrameName(data.info.frame) + " (field.frame sets it)");
  view.framedLo = flo;
  view.framedHi = fhi;
  if (!request.given) {
    Vec3d &lo = view.framedLo, &hi = view.framedHi;
    // The emitter's modes and a threshold surface frame what they show (a surface inside a
    // fog's extent came out small); slice planes span the extent, which frames them.
    const bool framesVisible =
        !request.boxGiven && !request.frameExtent &&
        (desc.mode == Mode::Emitter || desc.mode == Mode::Xray || desc.mode == Mode::Threshold);
    if (request.boxGiven) {
      lo = request.boxLo;
      hi = request.boxHi;
    } else if (framesVisible) {
      visibleBox(view, lo, hi, opacity);
    }
    if (desc.image.aspectFromData)
      view.image = imageShapedTo(lo, hi, request, view.image, data.info.frame);
    view.camera =
        framingCamera(lo, hi, request, view.image.width, view.image.height, data.info.frame);
    if (framesVisible) {  // at zoom 1, which then magnifies the fitted frame
      CameraDesc unzoomed = view.camera;
      unzoomed.zoom = 1;
      view.camera = fitSilhouette(view, unzoomed, opacity);
      view.camera.zoom = request.zoom;
    }
    if (request.heightGiven && view.camera.projection == Projection::Orthographic)
      view.camera.height = request.height;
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
    // A still scene has no orbit: the frame's scene (its metadata) holds the orbited camera
    // itself, so the frame renders alone as it does in the animation.
    nlohmann::json scene = desc.source;
    scene["camera"] = placedCameraJson(view.camera);
    view.sceneJson = scene.dump();
  }

  // A left-handed world is drawn mirrored back (framing is symmetric about the view's centre
  // line, so its previews need not be).
  view.camera.mirrored = data.info.leftHanded;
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
