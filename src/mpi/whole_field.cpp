#include "whole_field.h"

#include <mpi.h>

#include "fieldray/util/error.h"

namespace fieldray::mpi {

WholeField agreeOnWholeField(const FieldInfo& slab) {
  const bool any = slab.finiteLo <= slab.finiteHi;
  // The min of lo, of −hi and of −(non-finite seen): one reduction.
  double mine[3] = {any ? slab.finiteLo : INFINITY, any ? -slab.finiteHi : INFINITY,
                    slab.nonFinite ? -1.0 : 0.0};
  double all[3];
  MPI_Allreduce(mine, all, 3, MPI_DOUBLE, MPI_MIN, MPI_COMM_WORLD);
  WholeField whole;
  if (all[0] <= -all[1]) whole.finite = {all[0], -all[1]};
  whole.nonFinite = all[2] < 0;
  return whole;
}

std::optional<FieldDesc> slabReload(const FieldDesc& slabDesc, const FieldInfo& slab,
                                    const WholeField& whole) {
  if (!(whole.finite.lo <= whole.finite.hi))
    throw InputError(slabDesc.file, slabDesc.path + ".file", "no finite sample in the data");
  FieldDesc again = slabDesc;
  bool differs = false;
  if (slab.nonFinite) {  // substituted by the slab's own extremes, or left (none finite)
    again.nonFiniteAs = whole.finite;
    differs = slab.finiteLo != whole.finite.lo || slab.finiteHi != whole.finite.hi;
  }
  if (slabDesc.value == FieldDesc::Value::Auto) {
    // What the single process decides from the whole field's values (magnitudeOf's auto).
    const bool magnitude = signedAmplitude(whole.finite.lo, whole.finite.hi, slab);
    again.value = magnitude ? FieldDesc::Value::Abs : FieldDesc::Value::Raw;
    differs |= magnitude;  // the first load read auto as raw
  }
  if (!differs) return std::nullopt;
  return again;
}

}  // namespace fieldray::mpi
