/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    A bound on one step that proves every intact bond on a rank passes
    cohesion bond/linear's two reach checks, so that pair_loop bonded may
    skip them per bond. The checks keep a bond within the contact distance
    (covered = (cdf - 1)*(ri + rj) past touching), where the pair loop still
    sees it:
      within_reach:           reach < covered (reach = reference gap + t_mu/kn)
      within_reach_next_step: gap + 2*max(vn, 0)*dt < covered
    An intact bond has gap <= reach (it breaks in tension beyond), |vn| is at
    most the sum of both speeds, and covered is at least (cdf - 1)*2*rmin.
    So both hold for every bond whose atoms are among those scanned when
      max_reach + 4*vmax*dt < (cdf - 1)*2*rmin
    with max_reach the largest reach of any intact bond and vmax, rmin the
    largest speed and smallest radius of those atoms. The margin (a part in
    1e9 of the covered distance) absorbs the checks' own rounding. Pure.
------------------------------------------------------------------------- */

#ifndef SLAKING_BOND_REACH_KERNEL_H
#define SLAKING_BOND_REACH_KERNEL_H

namespace SlakingBond {

// a part of the covered distance left to the checks' rounding
const double REACH_BOUND_MARGIN = 1e-9;

// max_reach < 0: no bound known (none scanned, or bonds may form): false
inline bool reach_checks_proven(double max_reach, double vmax, double dt, double reach_factor,
                                double rmin)
{
  if (!(max_reach >= 0.)) return false;
  const double covered_min = reach_factor*2.*rmin;
  return max_reach + 4.*vmax*dt < (1. - REACH_BOUND_MARGIN)*covered_min;
}

}  // namespace SlakingBond

#endif
