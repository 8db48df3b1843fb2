/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    The hand-over between the form_bonds command and the cohesion model
    bond/linear. form_bonds defines the global property bondFormationRequest
    (fix property/global, scalar 1), runs one force evaluation ("run 0"),
    and deletes it again. The model reads the request at each run's init,
    so it holds only while form_bonds runs; it counts every bond it forms
    in the per-atom property bondEvents, from which form_bonds reports.
------------------------------------------------------------------------- */

#ifndef SLAKING_BOND_LINEAR_FORMATION_H
#define SLAKING_BOND_LINEAR_FORMATION_H

#include "fix.h"
#include "modify.h"

namespace SlakingBond {

static const char * const FORMATION_REQUEST_ID = "bondFormationRequest";

inline bool formation_requested(LAMMPS_NS::Modify *modify)
{
  LAMMPS_NS::Fix *request = modify->find_fix_property(FORMATION_REQUEST_ID, "property/global",
                                                      "scalar", 0, 0, "form_bonds", false);
  return request && request->compute_scalar() != 0.;
}

}  // namespace SlakingBond

#endif
