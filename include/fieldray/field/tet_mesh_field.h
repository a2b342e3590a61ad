// A field on a mesh of linear tetrahedra, rendered exactly: inside a tet the field
// is linear, so along a ray it is linear within each tet and every segment integrates in
// closed form, with no sampling step.
//
// Traversal. The mesh's boundary faces are the field's extent surface (mesh 0 of the
// BoundaryScene), so Embree gives the intervals where a ray is inside the mesh, intersected
// with the bounding meshes and clip planes — non-convex meshes yield several intervals.
// Each interval starts with a point location (a uniform grid of tet lists; the tet the ray
// moves *into* from that point, so an entry through an edge or vertex picks a tet that holds
// length) and then walks cell to cell through face adjacency: the exit of a tet is the
// nearest of its face planes the ray leaves through, excluding the entry face, and the next
// tet is the neighbour across it. Every segment is [t_in, max(t_in, t_exit)] with t carried
// forward, so no length is counted twice; a ray through an edge or a vertex takes zero-length
// steps around it, and a walk that stalls or leaves the mesh before the interval ends
// re-locates at the current t, so no length is lost.
//
// Spaces: nodes, planes and gradients live in the fitted world of docs/design.md §2 after
// finalize().
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "fieldray/field/field.h"
#include "fieldray/field/tet_mesh.h"
#include "fieldray/math/affine.h"
#include "fieldray/math/geometry.h"
#include "fieldray/model/integrator.h"

namespace fieldray {

class TetMeshField {
 public:
  /// One tet, laid out for the walk. Face i is opposite node i.
  struct Tet {
    std::array<Vec3d, 4> normal;              ///< outward, unnormalised
    std::array<double, 4> offset;             ///< face plane: normal·x = offset
    std::array<std::int32_t, 4> neighbor;     ///< tet across face i, −1 on the boundary
    std::array<std::int8_t, 4> neighborFace;  ///< the same face's index in the neighbour
    Vec3d gradient;                           ///< v(x) = constant + gradient·x
    double constant = 0;
  };

  TetMesh mesh;  ///< nodes in the data's world until finalize(), then fitted
  std::vector<Tet> tets;
  std::vector<std::array<std::int32_t, 3>> boundaryFaces;  ///< outward node triples
  std::vector<std::int32_t> boundaryTet;                   ///< the tet of each boundary face
  std::vector<std::int8_t> boundaryTetFace;                ///< its face index in that tet
  ValueRange valueRange;  ///< of the node values: the default normalisation
  /// No sampling lattice: marchSpan (threshold search) then samples only span ends (the tet
  /// faces), and the emitter integrates each tet segment exactly (integrateExact).
  double latticeStep(double) const { return std::numeric_limits<double>::infinity(); }
  static constexpr SegmentPath kSegmentPath = SegmentPath::ExactCells;

  /// Adjacency and boundary faces (InputError for a face shared by more than two tets), and
  /// the value range of the node values.
  static TetMeshField fromMesh(TetMesh mesh, const std::string& file, const std::string& jsonPath);

  /// Maps the nodes by `fittedFromWorld` and builds the planes, gradients and locator.
  void finalize(const Affine& fittedFromWorld);

  TriangleMesh extentMesh() const;
  /// The bounding box of the nodes.
  void nodeBounds(Vec3d& lo, Vec3d& hi) const;

  /// The tet the ray o + t·d moves into from t (the one holding the longest length beyond t
  /// among those containing the point), its exit t and exit face; false if none.
  bool locateForward(const Vec3d& o, const Vec3d& d, double t, std::int32_t& tet, double& exitT,
                     int& exitFace) const;
  /// A tet containing point x (with a small tolerance), or −1.
  std::int32_t locatePoint(const Vec3d& x) const;
  double valueIn(std::int32_t tet, const Vec3d& x) const {
    return tets[tet].constant + tets[tet].gradient.dot(x);
  }

  /// Exit of ray o + t·d from `tet` entered through face `entry` (−1: none) at tIn.
  void exitOf(std::int32_t tet, int entry, const Vec3d& o, const Vec3d& d, double tIn,
              double& exitT, int& exitFace) const {
    const Tet& k = tets[tet];
    exitT = std::numeric_limits<double>::infinity();
    exitFace = -1;
    for (int i = 0; i < 4; ++i) {
      if (i == entry) continue;
      const double nd = k.normal[i].dot(d);
      if (nd <= 0) continue;
      const double ti = (k.offset[i] - k.normal[i].dot(o)) / nd;
      if (ti < exitT) {
        exitT = ti;
        exitFace = i;
      }
    }
    if (exitT < tIn) exitT = tIn;
  }

  /// Calls segment(tet, ta, tb) for the tets along [a, b] of ray o + t·d, front to back,
  /// contiguous (tb of one = ta of the next); returns the number of tets crossed. `entryFace`:
  /// the boundary face the ray enters through at a (from Embree), or −1 to locate a.
  template <class SegmentFn>
  std::size_t walk(const Vec3d& o, const Vec3d& d, double a, double b, std::int32_t entryFace,
                   SegmentFn&& segment) const {
    const double eps = 1e-9 * (1 + std::abs(b));
    std::int32_t k;
    double exitT;
    int face;
    double t = a;
    std::size_t crossed = 0;
    int stalled = 0;
    if (entryFace >= 0) {
      k = boundaryTet[entryFace];
      exitOf(k, boundaryTetFace[entryFace], o, d, t, exitT, face);
    }
    if (entryFace < 0 || face < 0) {
      if (!locateForward(o, d, t, k, exitT, face)) return 0;
    }
    for (std::size_t guard = 0; guard < 4 * tets.size() + 16; ++guard) {
      const double end = exitT < b - eps ? exitT : b;
      segment(k, t, end);
      ++crossed;
      if (end >= b) break;
      stalled = end - t < eps ? stalled + 1 : 0;
      t = end;
      const std::int32_t next = face >= 0 ? tets[k].neighbor[face] : -1;
      if (next >= 0 && stalled < 64) {
        const int entry = tets[k].neighborFace[face];
        k = next;
        exitOf(k, entry, o, d, t, exitT, face);
        if (face < 0 && !locateForward(o, d, t, k, exitT, face)) break;
      } else if (!locateForward(o, d, t, k, exitT, face)) {
        break;  // outside every tet although S says inside: a crack in the mesh
      } else {
        stalled = 0;
      }
    }
    return crossed;
  }

  struct ThreadState {};
  ThreadState threadState() const { return {}; }

  /// Reads the field along one ray. The walk tells it which tet the current span lies in;
  /// other t (a threshold hit, a slice plane) are located in the mesh. Outside every tet (a
  /// crack) the value is NaN, which normalises to ρ = 0 and is inside no threshold.
  class RaySampler {
   public:
    RaySampler(const TetMeshField& f, const WorldRay& ray)
        : field_(&f), o_(ray.eye()), d_(ray.dir()) {}
    double value(double t) const {
      const std::int32_t k = tetAt(t);
      return k >= 0 ? field_->valueIn(k, o_ + d_ * t) : kOutside;
    }
    double value(double t, Vec3d& worldGradient) const {
      const std::int32_t k = tetAt(t);
      worldGradient = k >= 0 ? field_->tets[k].gradient : Vec3d(0, 0, 0);
      return k >= 0 ? field_->valueIn(k, o_ + d_ * t) : kOutside;
    }
    void setSpan(std::int32_t tet, double a, double b) const {
      tet_ = tet;
      a_ = a;
      b_ = b;
    }
    const Vec3d& origin() const { return o_; }
    const Vec3d& direction() const { return d_; }

   private:
    static constexpr double kOutside = std::numeric_limits<double>::quiet_NaN();
    std::int32_t tetAt(double t) const {
      const double eps = 1e-9 * (1 + std::abs(t));
      if (tet_ >= 0 && t >= a_ - eps && t <= b_ + eps) return tet_;
      return field_->locatePoint(o_ + d_ * t);
    }
    const TetMeshField* field_;
    Vec3d o_, d_;
    mutable std::int32_t tet_ = -1;
    mutable double a_ = 0, b_ = 0;
  };
  RaySampler raySampler(const WorldRay& ray) const { return RaySampler(*this, ray); }

  /// The emitter over the tets of every interval, each tet segment one exact linear segment
  /// (defined below).
  template <bool kPhase, class PhaseT, class Sink>
  void integrateExact(const WorldRay& ray, const std::vector<RayInterval>& intervals,
                      ThreadState& state, const Normalization& norm, const PhaseT& phase,
                      Sink& integrator) const;

  /// Calls march(a, b) once per tet segment of `iv` (the generic marchSpan then samples the
  /// two ends, which is exact: the field is linear in between).
  template <class MarchFn>
  void forEachSpan(const RaySampler& sampler, const RayInterval& iv, ThreadState&,
                   MarchFn&& march) const {
    walk(sampler.origin(), sampler.direction(), iv.t0, iv.t1, iv.entryPrim,
         [&](std::int32_t k, double a, double b) {
           sampler.setSpan(k, a, b);
           march(a, b);
         });
  }

 private:
  /// Uniform grid of tet lists over the mesh's bounds (CSR), for point location.
  Vec3d gridMin_, gridCell_;
  std::array<int, 3> gridRes_{1, 1, 1};
  std::vector<std::uint32_t> cellStart_, cellTets_;
  void buildLocator();
  template <class Fn>
  void forCandidates(const Vec3d& x, Fn&& fn) const;
};

/// The emitter over a tet mesh: v is linear along each tet segment, so the segment is split
/// where v crosses a bend of the density map (the range's 0 and 1, or the transfer function's
/// knots) and every piece is one exact linear segment of ρ. With a phase function j is the
/// piece's own: the gradient is constant in a tet and dρ/dv constant on a piece.
template <bool kPhase, class PhaseT, class Sink>
void TetMeshField::integrateExact(const WorldRay& ray, const std::vector<RayInterval>& intervals,
                                  ThreadState&, const Normalization& norm, const PhaseT& phase,
                                  Sink& integrator) const {
  const TetMeshField& field = *this;
  const Vec3d o = ray.eye(), d = ray.dir();
  norm.visit([&](const auto& map) {
    for (const RayInterval& iv : intervals) {
      field.walk(o, d, iv.t0, iv.t1, iv.entryPrim, [&](std::int32_t k, double a, double b) {
        const TetMeshField::Tet& tet = field.tets[k];
        // v(t) = v0 + dv·t, the raw value along the segment.
        const double v0 = tet.constant + tet.gradient.dot(o), dv = tet.gradient.dot(d);
        const double va = v0 + dv * a, vb = v0 + dv * b;
        if (!integrator.inRun()) integrator.begin(a, map.density(va), 1);
        double tPrev = a, vPrev = va;
        auto piece = [&](double t1, double v1) {
          double j = 1;
          if constexpr (kPhase) {
            j = phase(tet.gradient * map.slope(0.5 * (vPrev + v1)));
            integrator.extend(tPrev, map.density(vPrev), j);  // zero length: the piece's j
          }
          integrator.extend(t1, map.density(v1), j);
          tPrev = t1, vPrev = v1;
        };
        map.forEachBend(va, vb, [&](double u) { piece((u - v0) / dv, u); });
        piece(b, vb);
      });
      integrator.endRun();
    }
  });
}

}  // namespace fieldray
