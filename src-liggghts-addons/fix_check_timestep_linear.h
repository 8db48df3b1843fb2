/* ----------------------------------------------------------------------
   Slaking DEM add-ons for LIGGGHTS 3.8. GPL v2 or later, as LIGGGHTS.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(check/timestep/linear,FixCheckTimestepLinear)

#else

#ifndef LMP_FIX_CHECK_TIMESTEP_LINEAR_H
#define LMP_FIX_CHECK_TIMESTEP_LINEAR_H

#include "fix.h"

namespace LAMMPS_NS {

// Checks the time step against the stability limit of linear contact springs
// (hooke/stiffness: kn given directly), at each run's start and every N steps, so
// masses that change during a run (swelling with constant density) are followed.
class FixCheckTimestepLinear : public Fix {
 public:
  FixCheckTimestepLinear(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void setup(int);
  void end_of_step();
  double compute_vector(int);

 private:
  void check();
  double smallest_reduced_mass();

  double warn_fraction;    // warn when dt exceeds this fraction of dt_crit
  double error_fraction;   // stop when dt exceeds this fraction of dt_crit
  double max_normal_stiffness;
  double critical_timestep;
  double timestep_fraction;
  double min_reduced_mass;
  bool warned;
};

}

#endif
#endif
