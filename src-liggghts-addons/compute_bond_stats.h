/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    compute bond/stats: global counts of the bonds of cohesion bond/linear.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS

ComputeStyle(bond/stats,ComputeBondStats)

#else

#ifndef LMP_COMPUTE_BOND_STATS_H
#define LMP_COMPUTE_BOND_STATS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeBondStats : public Compute {
 public:
  ComputeBondStats(class LAMMPS *, int &iarg, int, char **);
  ~ComputeBondStats();
  void init();
  void compute_vector();

 private:
  class PairGran *pair;
  class FixPropertyAtom *fix_events;
  int state_offset;
  double reported_missing;  // formed - intact - broken at the last warning
  long count_intact();
  void report_mismatch();
};

}

#endif
#endif
