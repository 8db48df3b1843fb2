/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    The hand-over between the form_bonds command and the cohesion model
    bond/linear: form_bonds raises the request, runs one force evaluation
    ("run 0"), and the contact model bonds the contacts it sees in it.
    One request per LAMMPS instance.
------------------------------------------------------------------------- */

#ifndef SLAKING_BOND_LINEAR_FORMATION_H
#define SLAKING_BOND_LINEAR_FORMATION_H

#include <map>

namespace SlakingBond {

struct FormationRequest {
  bool active;          // bond the contacts of the next force evaluation
  long formed_local;    // bonds formed on this rank (each pair counted once)
  long formed_at_gap_local;
  FormationRequest() : active(false), formed_local(0), formed_at_gap_local(0) {}
};

inline FormationRequest &formation_request(const void *lammps_instance)
{
  static std::map<const void *, FormationRequest> requests;
  return requests[lammps_instance];
}

// Columns of the per-atom property bondEvents (fix property/atom, restart yes):
// events are counted on one atom of each pair, so sums over atoms count pairs.
enum BondEventColumn {
  EVENT_FORMED = 0,
  EVENT_BROKEN_TENSION = 1,
  EVENT_BROKEN_SHEAR = 2,
  EVENT_BROKEN_SWELLING = 3,
  EVENT_BROKEN_SHRINKING = 4,
  N_BOND_EVENTS = 5
};

// Phase codes of fix swell/shrink, read through Fix::compute_vector(0).
enum SwellPhase { PHASE_SWELLING = 1, PHASE_SHRINKING = 3 };

}  // namespace SlakingBond

#endif
