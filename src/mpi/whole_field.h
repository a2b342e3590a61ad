// What the ranks of fieldray-mpi agree on before a slab of the field becomes scene data
// (docs/design.md §12): everything a loader derives from the values must be the whole field's,
// not the slab's, or each rank renders a different field. A slab is loaded with FieldDesc::slab
// (no error for a slab without a finite sample; field.value auto reads as raw); the ranks then
// reduce the slabs' finite extremes and non-finite counts, and a slab whose substitutes or
// magnitude differ from the whole field's is loaded again with them given.
#pragma once

#include <optional>

#include "fieldray/field/field_info.h"
#include "fieldray/io/field_desc.h"
#include "stages.h"

namespace fieldray::mpi {

/// The whole field, from every rank's slab. Collective.
struct WholeField {
  ValueRange finite{1, 0};  ///< the finite min and max of all values read (lo > hi: none)
  bool nonFinite = false;   ///< some rank read a NaN or ±inf
};
WholeField agreeOnWholeField(const FieldInfo& slab);

/// The description that loads this rank's slab as a part of `whole`, when the first load (from
/// `slabDesc`, giving `slab`) is not one: non-finite samples need the whole's extremes, or
/// field.value auto decides for the magnitude. Throws InputError when no value is finite.
std::optional<FieldDesc> slabReload(const FieldDesc& slabDesc, const FieldInfo& slab,
                                    const WholeField& whole);

/// Loads this rank's slab with `load(desc)` inside a stage, agrees on the whole field, and
/// loads again where slabReload says. Collective; a failing load throws Stages::Reported.
template <class Load>
auto loadSlab(Stages& stages, FieldDesc desc, Load&& load) -> decltype(load(desc)) {
  desc.slab = true;
  decltype(load(desc)) part;
  if (const int failed = stages.run([&] { part = load(desc); })) throw Stages::Reported{failed};
  if (const auto again = slabReload(desc, part.info, agreeOnWholeField(part.info)))
    part = load(*again);
  return part;
}

}  // namespace fieldray::mpi
