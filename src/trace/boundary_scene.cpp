#include "fieldray/trace/boundary_scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fieldray {

EmbreeDevice::EmbreeDevice() : device_(rtcNewDevice(nullptr)) {
  if (!device_) throw std::runtime_error("cannot create an Embree device");
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

BoundaryScene::BoundaryScene() : scene_(rtcNewScene(device_.get())) {
  if (!scene_) throw std::runtime_error("cannot create an Embree scene");
  rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST | RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION);
}

BoundaryScene::~BoundaryScene() { rtcReleaseScene(scene_); }

std::uint32_t BoundaryScene::addMesh(const TriangleMesh& mesh, Side side) {
  RTCGeometry geometry = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.vertices.size()));
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (int a = 0; a < 3; ++a) vertices[3 * i + a] = float(mesh.vertices[i][a]);
  Mesh record{side, {}};
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& tri = mesh.triangles[i];
    for (int a = 0; a < 3; ++a) indices[3 * i + a] = tri[a];
    const Vec3d& v0 = mesh.vertices[tri[0]];
    const Vec3d n = (mesh.vertices[tri[1]] - v0).cross(mesh.vertices[tri[2]] - v0);
    record.planes.push_back({n, n.dot(v0)});
  }
  rtcCommitGeometry(geometry);
  const unsigned id = rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);  // the scene holds its own reference
  if (id != meshes_.size()) throw std::logic_error("unexpected Embree geometry id");
  meshes_.push_back(std::move(record));
  return id;
}

void BoundaryScene::commit() { rtcCommitScene(scene_); }

Vec3d BoundaryScene::unitNormal(std::uint32_t mesh, std::uint32_t prim) const {
  const Vec3d& n = meshes_[mesh].planes[prim].normal;
  const double length = n.length();
  return length > 0 ? n / length : Vec3d(0, 0, 0);
}

namespace {

/// Embree passes our context pointer back to the filter; the collector extends it.
struct HitCollector {
  RTCIntersectContext context;
  std::vector<BoundaryScratch::RawHit>* hits;
};

void collectAndReject(const RTCFilterFunctionNArguments* args) {
  auto* collector = reinterpret_cast<HitCollector*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    collector->hits->push_back(
        {RTCHitN_geomID(args->hit, args->N, i), RTCHitN_primID(args->hit, args->N, i)});
    args->valid[i] = 0;  // reject, so traversal goes on to every other crossing
  }
}

}  // namespace

void BoundaryScene::intervals(const WorldRay& ray, const std::vector<ClipPlane>& clips,
                              BoundaryScratch& scratch, std::vector<RayInterval>& out) const {
  out.clear();
  auto& crossings = scratch.crossings;
  auto& raw = scratch.raw;
  crossings.clear();
  raw.clear();

  HitCollector collector;
  rtcInitIntersectContext(&collector.context);
  collector.context.filter = collectAndReject;
  collector.hits = &raw;

  RTCRayHit rh;
  const Vec3d& o = ray.eye();
  const Vec3d& d = ray.dir();
  rh.ray.org_x = float(o.x());
  rh.ray.org_y = float(o.y());
  rh.ray.org_z = float(o.z());
  rh.ray.dir_x = float(d.x());
  rh.ray.dir_y = float(d.y());
  rh.ray.dir_z = float(d.z());
  rh.ray.tnear = 0;
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = ~0u;
  rh.ray.flags = 0;
  rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &collector.context, &rh);

  // Refine each crossing in double against its triangle's plane; drop grazing hits.
  for (const auto& h : raw) {
    const Plane& p = meshes_[h.geomID].planes[h.primID];
    const double nd = p.normal.dot(d);
    if (nd == 0) continue;
    const double t = (p.offset - p.normal.dot(o)) / nd;
    crossings.push_back({t < 0 ? 0 : t, h.geomID, h.primID, nd < 0});
  }
  std::sort(crossings.begin(), crossings.end(),
            [](const SurfaceCrossing& a, const SurfaceCrossing& b) {
              if (a.t != b.t) return a.t < b.t;
              if (a.mesh != b.mesh) return a.mesh < b.mesh;
              return a.entering > b.entering;
            });
  // One crossing per mesh and direction at (numerically) the same t: an edge or vertex hit.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < crossings.size(); ++i) {
    bool duplicate = false;
    for (std::size_t k = kept; k-- > 0;) {
      if (crossings[i].t - crossings[k].t > 1e-9 * (1 + crossings[i].t)) break;
      if (crossings[k].mesh == crossings[i].mesh &&
          crossings[k].entering == crossings[i].entering) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) crossings[kept++] = crossings[i];
  }
  crossings.resize(kept);

  // Depth of the ray origin in each mesh: the ray leaves every closed mesh in the end.
  auto& depth = scratch.depth;
  depth.assign(meshes_.size(), 0);
  for (const SurfaceCrossing& c : crossings) depth[c.mesh] += c.entering ? -1 : 1;
  auto insideS = [&] {
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
      const bool in = depth[m] > 0;
      if (in != (meshes_[m].side == Side::Inside)) return false;
    }
    return true;
  };
  bool inside = insideS();
  double start = 0;
  std::int32_t entry = -1;
  for (const SurfaceCrossing& c : crossings) {
    depth[c.mesh] += c.entering ? 1 : -1;
    const bool now = insideS();
    if (now && !inside) {
      start = c.t;
      entry = c.mesh == 0 && c.entering ? std::int32_t(c.prim) : -1;
    }
    if (!now && inside && c.t > start) out.push_back({start, c.t, entry});
    inside = now;
  }

  clipIntervals(clips, ray, out);
}

}  // namespace fieldray
