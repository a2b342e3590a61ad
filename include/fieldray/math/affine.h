// An affine map y = A x + b between two coordinate spaces (index, world, fitted world).
#pragma once

#include <openvdb/math/Mat3.h>

#include "fieldray/math/geometry.h"

namespace fieldray {

using Mat3d = openvdb::math::Mat3d;

struct Affine {
  Mat3d linear = Mat3d::identity();
  Vec3d offset{0, 0, 0};

  Vec3d apply(const Vec3d& x) const { return linear * x + offset; }
  Vec3d applyLinear(const Vec3d& v) const { return linear * v; }
  Affine inverse() const {
    Affine inv;
    inv.linear = linear.inverse();
    inv.offset = -(inv.linear * offset);
    return inv;
  }
  /// (this ∘ inner)(x) = this(inner(x))
  Affine after(const Affine& inner) const {
    Affine out;
    out.linear = linear * inner.linear;
    out.offset = linear * inner.offset + offset;
    return out;
  }
  static Affine scaleTranslate(const Vec3d& scale, const Vec3d& translate) {
    Affine a;
    a.linear = Mat3d(scale[0], 0.0, 0.0, 0.0, scale[1], 0.0, 0.0, 0.0, scale[2]);
    a.offset = translate;
    return a;
  }
};

}  // namespace fieldray
