// The field interface: what the tile loop and the integrators need of a field type, written
// down once and checked at compile time (docs/design.md §7; adding one: §8).
//
// A field type F (GridField, ChargesField, TetMeshField) is a concrete class, held in the
// Field variant of scene_data.h; the tile loop dispatches on it once per tile and runs code
// specialised for it, so nothing here is virtual. F provides:
//
//   F::RaySampler                 reads raw values along one ray: value(t), value(t, gradient)
//   raySampler(ray)               a RaySampler for a world ray
//   F::ThreadState, threadState() per-thread traversal state (HDDA walker, scratch), reused
//   forEachSpan(s, iv, st, fn)    calls fn(a, b) for the parts of interval iv to be sampled
//   extentMesh()                  the closed surface of the field's extent, in its world
//   latticeStep(fraction)         the world step of the sampling lattice for model.step
//   valueRange                    the data's own value range (the default normalisation)
//   kSegmentPath                  Lattice: the generic lattice march (ray_march.h) integrates
//                                 it; ExactCells: the field integrates its own cells exactly
//                                 and must provide integrateExact<kPhase>(ray, intervals,
//                                 state, normalization, phase, integrator).
//
// FIELDRAY_CHECK_FIELD(F) asserts all of it, so a field whose cells are linear cannot lose
// its exact path by a typo and fall back silently on sampling.
#pragma once

#include <type_traits>
#include <utility>
#include <vector>

#include "fieldray/math/geometry.h"
#include "fieldray/math/normalization.h"

namespace fieldray {

class PropertyIntegrator;

enum class SegmentPath { Lattice, ExactCells };

namespace field_check {

struct AnyPhase {
  double operator()(const Vec3d&) const { return 1; }
};
struct AnyMarch {
  void operator()(double, double) const {}
};

template <class F, class = void>
struct HasSampling : std::false_type {};
template <class F>
struct HasSampling<
    F,
    std::void_t<
        typename F::RaySampler, typename F::ThreadState,
        decltype(std::declval<const F&>().raySampler(std::declval<const WorldRay&>())),
        decltype(std::declval<const F&>().threadState()),
        decltype(std::declval<const typename F::RaySampler&>().value(0.0)),
        decltype(std::declval<const typename F::RaySampler&>().value(0.0, std::declval<Vec3d&>())),
        decltype(std::declval<const F&>().forEachSpan(
            std::declval<const typename F::RaySampler&>(), std::declval<const RayInterval&>(),
            std::declval<typename F::ThreadState&>(), AnyMarch{})),
        decltype(std::declval<const F&>().extentMesh()),
        decltype(std::declval<const F&>().latticeStep(0.5)),
        decltype(std::declval<const F&>().valueRange), decltype(F::kSegmentPath)>>
    : std::true_type {};

template <class F, class = void>
struct HasExactPath : std::false_type {};
template <class F>
struct HasExactPath<
    F, std::void_t<decltype(std::declval<const F&>().template integrateExact<false>(
           std::declval<const WorldRay&>(), std::declval<const std::vector<RayInterval>&>(),
           std::declval<typename F::ThreadState&>(), std::declval<const Normalization&>(),
           AnyPhase{}, std::declval<PropertyIntegrator&>()))>> : std::true_type {};

}  // namespace field_check

template <class F>
constexpr bool kIsField = field_check::HasSampling<F>::value;

template <class F>
constexpr bool kHasExactPath = field_check::HasExactPath<F>::value;

#define FIELDRAY_CHECK_FIELD(F)                                                               \
  static_assert(::fieldray::kIsField<F>, #F " lacks part of the field interface (field.h)");  \
  static_assert(                                                                              \
      F::kSegmentPath != ::fieldray::SegmentPath::ExactCells || ::fieldray::kHasExactPath<F>, \
      #F " declares exact cells but has no integrateExact<kPhase>(...)")

}  // namespace fieldray
