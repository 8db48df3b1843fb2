/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    fix escape/stop: particles of the group that have left a region (the
    scene) are stopped where they are, every N steps: their velocity and
    spin are set to zero and the kinetic energy taken is reported. Nothing
    is deleted, so no particle, bond event or history is lost. Why: a
    fragment thrown out of a brittle failure flies on ballistically; in a
    shrink-wrapped box it stretches the box, the bins and the ranks'
    slabs, and at tens of m/s it forces a neighbour rebuild every few
    steps (docs/fix_escape_stop.txt).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(escape/stop,FixEscapeStop)

#else

#ifndef LMP_FIX_ESCAPE_STOP_H
#define LMP_FIX_ESCAPE_STOP_H

#include <string>
#include <vector>
#include "fix.h"
#include "fix_keywords.h"

namespace LAMMPS_NS {

class FixEscapeStop : public Fix {
 public:
  FixEscapeStop(class LAMMPS *, int, char **);
  int setmask();
  void init();
  void end_of_step();
  double compute_vector(int);

 private:
  static const std::vector<SlakingKeywords::Keyword> &keywords();

  std::string region_id;
  class Region *scene;
  double held;              // particles of the group outside the region at the last check
  double energy_taken;      // kinetic energy set to zero in this run, J
  double fastest_taken;     // the largest speed set to zero in this run, m/s
};

}

#endif
#endif
