// One rank's share of a ray (docs/design.md §12). The space is cut into slabs by parallel
// planes; every segment of the single-process march is integrated by exactly one slab's
// owner, so the parts composite (model/integrator.h) to the single-process properties:
//   - on a sampling lattice a segment belongs to the slab that holds its start (its end is
//     read from the ghost layer), so the lattice t0 + k·h stays the single machine's;
//   - an exact linear segment (a tet's) is split where it crosses a slab plane, which is exact
//     because ρ is linear on it, and each piece belongs to the slab that holds its start.
// A slab is convex, so a ray's owned segments are one contiguous stretch of it per slab.
#pragma once

#include <cmath>

namespace fieldray {

/// The slab lo ≤ n·x < hi of the fitted world (n a unit axis), as seen along one ray:
/// s(t) = s0 + t·ds.
struct RaySlab {
  double s0 = 0, ds = 0, lo = -HUGE_VAL, hi = HUGE_VAL;
  bool owns(double t) const {
    const double s = s0 + t * ds;
    return s >= lo && s < hi;
  }
  /// The ray parameters in (ta, tb) where it crosses a slab plane, in order (at most two).
  template <class Fn>
  void forEachCrossing(double ta, double tb, Fn&& fn) const {
    if (ds == 0) return;
    double t[2] = {(lo - s0) / ds, (hi - s0) / ds};
    if (t[0] > t[1]) std::swap(t[0], t[1]);
    for (double c : t)
      if (c > ta && c < tb && std::isfinite(c)) fn(c);
  }
};

/// The owner test of AttributeSink (model/attribute_integrator.h) for one slab: a segment's
/// attributes belong to the slab that holds its start, even where OwnedSegments cuts it.
struct SlabOwner {
  const RaySlab* slab;
  bool owns(double t) const { return slab->owns(t); }
};

/// A sink for marchSpan and the exact paths that forwards only this slab's segments to
/// `inner` (a PropertyIntegrator). kSplit: split segments at the slab planes (exact cells).
template <class Inner, bool kSplit>
class OwnedSegments {
 public:
  OwnedSegments(Inner& inner, const RaySlab& slab) : inner_(inner), slab_(slab) {}

  bool inRun() const { return open_; }
  double lastT() const { return prev_.t; }
  bool done() const { return inner_.done(); }  // a search that found its crossing

  void begin(double t, double rho, double j = 1) {
    prev_ = {t, rho, j};
    open_ = true;
    segments_ = 0;
    forwarding_ = false;
  }
  void extend(double t, double rho, double j = 1) {
    const Sample next{t, rho, j};
    if constexpr (kSplit) {
      slab_.forEachCrossing(prev_.t, t, [&](double c) {
        const double f = (c - prev_.t) / (t - prev_.t);
        const Sample cut{c, prev_.rho + f * (rho - prev_.rho), prev_.j + f * (j - prev_.j)};
        segment(cut);
      });
    }
    segment(next);
  }
  void endRun() {
    // A run of one sample has no segment: its sample (a peak, perhaps) is the owner's.
    if (segments_ == 0 && open_ && slab_.owns(prev_.t)) {
      inner_.begin(prev_.t, prev_.rho, prev_.j);
      forwarding_ = true;
    }
    if (forwarding_) inner_.endRun();
    open_ = forwarding_ = false;
  }

 private:
  struct Sample {
    double t = 0, rho = 0, j = 1;
  };
  void segment(const Sample& next) {
    ++segments_;
    if (slab_.owns(prev_.t)) {
      if (!forwarding_) inner_.begin(prev_.t, prev_.rho, prev_.j);
      forwarding_ = true;
      inner_.extend(next.t, next.rho, next.j);
    } else if (forwarding_) {
      inner_.endRun();  // left the slab (a slab is convex: within a run this happens once)
      forwarding_ = false;
    }
    prev_ = next;
  }

  Inner& inner_;
  const RaySlab& slab_;
  Sample prev_;
  bool open_ = false, forwarding_ = false;
  int segments_ = 0;
};

}  // namespace fieldray
