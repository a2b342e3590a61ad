#include <algorithm>
#include <cmath>

#include "fieldray/error.h"
#include "fieldray/field_loaders.h"
#include "fieldray/mesh_io.h"
#include "fieldray/scene.h"

namespace fieldray {
namespace {

void boundsOf(const TriangleMesh& mesh, Vec3d& lo, Vec3d& hi) {
  lo = Vec3d(1e300, 1e300, 1e300);
  hi = -lo;
  for (const Vec3d& v : mesh.vertices)
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], v[a]);
      hi[a] = std::max(hi[a], v[a]);
    }
}

}  // namespace

std::unique_ptr<Scene> buildScene(const SceneDesc& desc) {
  auto scene = std::make_unique<Scene>();
  scene->desc = desc;
  const double step = desc.model.step;

  // Load in the data's own world, then fit (DESIGN §2).
  // One extension, two datasets: a legacy VTK file may hold an unstructured grid (a mesh).
  const FieldDesc::Type type =
      desc.field.type == FieldDesc::Type::Vtk && isVtkUnstructured(desc.field.file)
          ? FieldDesc::Type::Mesh
          : desc.field.type;
  if (type == FieldDesc::Type::Mesh)
    scene->field = loadMeshField(desc.field);
  else if (type == FieldDesc::Type::Charges)
    scene->field = makeChargesField(desc.field);
  else
    scene->field = loadGridField(desc.field);
  Vec3d lo, hi;
  std::visit([&](const auto& f) { boundsOf(f.extentMesh(), lo, hi); }, scene->field);
  if (desc.fit == Fit::Unit) {
    const Vec3d size = hi - lo;
    const double longest = std::max({size.x(), size.y(), size.z()});
    scene->fitScale = longest > 0 ? 1 / longest : 1;
    scene->fitCentre = 0.5 * (lo + hi);
  }
  const double s = scene->fitScale;
  const Vec3d c = scene->fitCentre;
  const Affine fittedFromWorld = Affine::scaleTranslate(Vec3d(s, s, s), -c * s);

  if (auto* grid = std::get_if<GridField>(&scene->field)) {
    grid->worldFromIndex = fittedFromWorld.after(grid->worldFromIndex);
    grid->finalize(step);
    scene->rangeLo = grid->lo;
    scene->rangeHi = grid->lo + (grid->invSpan > 0 ? 1 / grid->invSpan : 0);
  } else if (auto* mesh = std::get_if<TetMeshField>(&scene->field)) {
    mesh->finalize(fittedFromWorld);
    scene->rangeLo = mesh->lo;
    scene->rangeHi = mesh->lo + (mesh->invSpan > 0 ? 1 / mesh->invSpan : 0);
  } else if (auto* charges = std::get_if<ChargesField>(&scene->field)) {
    for (auto& q : charges->charges) {
      q.position = fittedFromWorld.apply(q.position);
      q.charge /= s;  // |x − p| shrinks by s, v must not change
    }
    charges->boxMin = fittedFromWorld.apply(charges->boxMin);
    charges->boxMax = fittedFromWorld.apply(charges->boxMax);
    const Vec3d size = charges->boxMax - charges->boxMin;
    charges->step = step * std::max({size.x(), size.y(), size.z()}) / 256;
    scene->rangeLo = charges->lo;
    scene->rangeHi = charges->lo + (charges->invSpan > 0 ? 1 / charges->invSpan : 0);
  }

  scene->boundary = std::make_unique<BoundaryScene>();
  TriangleMesh extent;
  std::visit([&](const auto& f) { extent = f.extentMesh(); }, scene->field);
  scene->boundary->addMesh(extent, BoundaryScene::Side::Inside);
  scene->surfaces.push_back({});
  for (const BoundDesc& b : desc.bounds) {
    TriangleMesh mesh = loadTriangleMesh(b.file, b.path + ".mesh");
    Affine worldFromMesh;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) worldFromMesh.linear(r, c) = b.linear[3 * r + c];
    worldFromMesh.offset = b.offset;
    const Affine fittedFromMesh = fittedFromWorld.after(worldFromMesh);
    for (Vec3d& v : mesh.vertices) v = fittedFromMesh.apply(v);
    const MeshReport report = checkClosedMesh(mesh, b.file, b.path + ".mesh");
    if (report.flipped)
      scene->warnings.push_back(b.file + ": " + b.path +
                                ".mesh: the mesh faces inward; flipped it outward");
    if (report.droppedDegenerate)
      scene->warnings.push_back(b.file + ": " + b.path + ".mesh: dropped " +
                                std::to_string(report.droppedDegenerate) + " degenerate triangles");
    scene->boundary->addMesh(mesh,
                             b.inside ? BoundaryScene::Side::Inside : BoundaryScene::Side::Outside);
    scene->surfaces.push_back({b.drawSurface, b.surfaceOpacity, b.surfaceColor});
    scene->drawsSurfaces |= b.drawSurface;
  }
  for (const ClipDesc& c : desc.clips) {
    // Planes are given in the field's world; the fit is a uniform scale plus a shift.
    scene->boundary->addClipPlane(fittedFromWorld.apply(c.point), c.normal);
  }

  Vec3d flo, fhi;
  boundsOf(extent, flo, fhi);
  scene->camera = desc.camera.given ? desc.camera : framingCamera(flo, fhi);
  if (desc.orbitDegrees != 0) {
    // Rodrigues' rotation about the animation axis through the target.
    const Vec3d k = desc.animation.axis;
    const double a = desc.orbitDegrees * M_PI / 180, c = std::cos(a), s = std::sin(a);
    auto rotate = [&](const Vec3d& v) { return v * c + k.cross(v) * s + k * (k.dot(v) * (1 - c)); };
    scene->camera.eye = scene->camera.target + rotate(scene->camera.eye - scene->camera.target);
    scene->camera.up = rotate(scene->camera.up);
  }

  if (desc.mode == Mode::Slice) {
    for (const SlicePlane& p : desc.slices.planes) {
      FittedPlane plane;
      if (p.axis >= 0) {
        plane.point = 0.5 * (flo + fhi);
        plane.point[p.axis] = flo[p.axis] + p.at * (fhi[p.axis] - flo[p.axis]);
        plane.normal = Vec3d(0, 0, 0);
        plane.normal[p.axis] = 1;
      } else {
        plane = {fittedFromWorld.apply(p.point), p.normal};
      }
      scene->slicePlanes.push_back(plane);
      // With the emitter, S loses the eye's side of every plane: the field shows behind them.
      if (desc.slices.emitter) {
        const double side = (scene->camera.eye - plane.point).dot(plane.normal);
        scene->boundary->addClipPlane(plane.point, side >= 0 ? plane.normal : -plane.normal);
      }
    }
  }
  scene->boundary->commit();
  scene->phase = PhaseFunction(desc.model.phase, desc.lights, desc.model.ambient);
  return scene;
}

}  // namespace fieldray
