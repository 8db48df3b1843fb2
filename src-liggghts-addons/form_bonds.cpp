/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    form_bonds: raises the formation request of cohesion bond/linear and
    runs one force evaluation ("run 0 post no"), in which the contact model
    bonds every overlapping pair (and, with bond_gap_tolerance > 0, every
    pair with a gap up to that tolerance) that is not bonded yet and has not
    broken before. It prints how many bonds formed.
------------------------------------------------------------------------- */

#include <mpi.h>
#include <cstdio>
#include "form_bonds.h"
#include "bond_linear_formation.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "modify.h"
#include "input.h"
#include "pair_gran.h"
#include "universe.h"

using namespace LAMMPS_NS;

void FormBonds::command(int narg, char ** /*arg*/)
{
  if (narg != 0)
    error->all(FLERR, "form_bonds takes no arguments (the gap tolerance is the pair style's "
               "bond_gap_tolerance setting)");
  PairGran *pg = force->pair ? dynamic_cast<PairGran*>(force->pair) : NULL;
  if (!pg || !pg->contact_match("cohesion", "bond/linear"))
    error->all(FLERR, "form_bonds needs a bond-capable pair style: define 'pair_style gran "
               "model hooke/stiffness tangential bond/history cohesion bond/linear ...' first");

  // The pair style creates the per-atom event counts (bondEvents) at its first init,
  // and LIGGGHTS sets a new fix's defaults after the setup force evaluation: give it
  // that first setup before counting bonds in it.
  Fix *events = modify->find_fix_property("bondEvents", "property/atom", "vector", 0, 0,
                                          "form_bonds", false);
  if (!events || events->just_created) input->one("run 0 post no");

  SlakingBond::FormationRequest &req = SlakingBond::formation_request(lmp);
  req.active = true;
  req.formed_local = req.formed_at_gap_local = 0;
  input->one("run 0 post no");
  req.active = false;

  long local[2] = { req.formed_local, req.formed_at_gap_local }, total[2];
  MPI_Allreduce(local, total, 2, MPI_LONG, MPI_SUM, world);
  if (comm->me == 0) {
    char msg[200];
    snprintf(msg, sizeof(msg), "form_bonds: %ld bonds formed (%ld of them across a gap)\n",
             total[0], total[1]);
    if (screen) fputs(msg, screen);
    if (logfile) fputs(msg, logfile);
  }
}
