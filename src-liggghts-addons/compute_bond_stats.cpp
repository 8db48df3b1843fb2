/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    compute bond/stats: a global vector, summed over all ranks, of
      1 intact bonds (counted in the contact history now)
      2 bonds broken in tension      3 bonds broken in shear
      4 bonds broken while fix swell/shrink swells
      5 bonds broken while it shrinks
      6 bonds formed in total
    2..6 are cumulative event counts kept per atom (property bondEvents), so
    they survive migration and restarts; intact + broken = formed, and the
    compute warns whenever that stops holding or either side falls (bonds lost
    with atoms).
------------------------------------------------------------------------- */

#include <mpi.h>
#include "compute_bond_stats.h"
#include <cmath>
#include <cstdio>
#include "atom.h"
#include "comm.h"
#include "slaking_layout.h"
#include "error.h"
#include "fix_property_atom.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "pair_gran_proxy.h"
#include "update.h"

using namespace LAMMPS_NS;

static const int N_STATS = 6;

ComputeBondStats::ComputeBondStats(LAMMPS *lmp, int &iarg, int narg, char **arg) :
  Compute(lmp, iarg, narg, arg), pair(NULL), fix_events(NULL), state_offset(-1),
  accounted_before(0.), formed_before(0.), missing_before(0.)
{
  if (narg != iarg)
    error->all(FLERR, "Illegal compute bond/stats command: it takes no arguments");
  vector_flag = 1;
  size_vector = N_STATS;
  extvector = 0;
  vector = new double[N_STATS];
}

ComputeBondStats::~ComputeBondStats()
{
  delete [] vector;
}

void ComputeBondStats::init()
{
  pair = force->pair ? dynamic_cast<PairGran*>(force->pair) : NULL;
  if (!pair || !pair->contact_match("cohesion", "bond/linear"))
    error->all(FLERR, "compute bond/stats needs pair_style gran with cohesion bond/linear");
  state_offset = static_cast<PairGranProxy*>(pair)->get_history_offset("bond_state");
  if (state_offset < 0)
    error->all(FLERR, "compute bond/stats: the pair style has no bond_state history");
  fix_events = static_cast<FixPropertyAtom*>(modify->find_fix_property(
      "bondEvents", "property/atom", "vector", SlakingBond::N_BOND_EVENTS, 0, style, false));
}

long ComputeBondStats::count_intact()
{
  NeighList *list = pair->list;
  NeighList *hlist = pair->listgranhistory;
  if (!list || !hlist || !hlist->firstdouble) return 0;
  const int nlocal = atom->nlocal;
  const int *tag = atom->tag;
  const int dnum = pair->dnum();
  long n = 0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const double *hist = hlist->firstdouble[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      // a pair straddling two ranks is listed on both: count it once
      if (j >= nlocal && tag[i] <= tag[j]) continue;
      if (hist[dnum*jj + state_offset] == SlakingBond::BOND_INTACT) n++;
    }
  }
  return n;
}

void ComputeBondStats::compute_vector()
{
  invoked_vector = update->ntimestep;
  double local[N_STATS] = {0., 0., 0., 0., 0., 0.};
  local[0] = count_intact();
  // bondEvents is created by the pair style at its first init
  if (!fix_events)
    fix_events = static_cast<FixPropertyAtom*>(modify->find_fix_property(
        "bondEvents", "property/atom", "vector", SlakingBond::N_BOND_EVENTS, 0, style, false));
  if (fix_events) {
    double **events = fix_events->array_atom;
    for (int i = 0; i < atom->nlocal; i++) {
      local[1] += events[i][SlakingBond::EVENT_BROKEN_TENSION];
      local[2] += events[i][SlakingBond::EVENT_BROKEN_SHEAR];
      local[3] += events[i][SlakingBond::EVENT_BROKEN_SWELLING];
      local[4] += events[i][SlakingBond::EVENT_BROKEN_SHRINKING];
      local[5] += events[i][SlakingBond::EVENT_FORMED];
    }
  }
  MPI_Allreduce(local, vector, N_STATS, MPI_DOUBLE, MPI_SUM, world);
  report_losses();
}

/* ----------------------------------------------------------------------
   Without losses intact + broken = formed, and both sides only grow. Atoms
   that leave a fixed boundary (LIGGGHTS ignores lost atoms by default) or
   are deleted take their bonds and the event counts they hold with them:
   say so, with the counts, each time that happens
------------------------------------------------------------------------- */

void ComputeBondStats::report_losses()
{
  const double accounted = vector[0] + vector[1] + vector[2];
  const double formed = vector[5];
  const bool lost = accounted < accounted_before || formed < formed_before ||
                    formed - accounted != missing_before;
  const double accounted_was = accounted_before, formed_was = formed_before;
  accounted_before = accounted;
  formed_before = formed;
  missing_before = formed - accounted;
  if (!lost) return;
  bigint nlocal = atom->nlocal, natoms_now = 0;
  MPI_Allreduce(&nlocal, &natoms_now, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (comm->me != 0) return;
  char msg[512];
  snprintf(msg, sizeof(msg), "compute bond/stats %s: at step " BIGINT_FORMAT " intact %.0f + "
           "broken %.0f = %.0f (before: %.0f), formed %.0f (before: %.0f): bonds or their "
           "counts vanished with lost or deleted atoms (" BIGINT_FORMAT " atoms now). "
           "'thermo_modify lost error' stops at the first lost atom",
           id, update->ntimestep, vector[0], vector[1] + vector[2], accounted, accounted_was,
           formed, formed_was, natoms_now);
  error->warning(FLERR, msg);
}
