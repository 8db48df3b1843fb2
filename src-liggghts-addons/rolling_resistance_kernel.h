/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    Rolling resistance with a virtual contact width w = b*Dbar: an
    incremental elastic rolling spring with a plastic cap (w/2)*Fn_eff.
    Pure physics, no LIGGGHTS includes: the rolling model bond/width calls
    it, the unit tests call it directly.
------------------------------------------------------------------------- */

#ifndef SLAKING_ROLLING_RESISTANCE_KERNEL_H
#define SLAKING_ROLLING_RESISTANCE_KERNEL_H

#include <algorithm>
#include <cmath>

namespace SlakingRolling {

// Harmonic mean diameter 2*Di*Dj/(Di+Dj); a wall contact uses Di.
inline double mean_diameter(double diameter_i, double diameter_j, bool is_wall)
{
  if (is_wall) return diameter_i;
  return 2.*diameter_i*diameter_j/(diameter_i + diameter_j);
}

// Virtual contact width w = b*Dbar.
inline double virtual_width(double width_ratio, double mean_diam)
{
  return width_ratio*mean_diam;
}

// Bending stiffness of a uniform bed of normal springs (total stiffness kn)
// over the virtual contact: a strip of width w in 2D (kn*w^2/12), a disc of
// diameter w in 3D (kn*w^2/16). Units N*m/rad.
inline double default_rolling_stiffness(double kn, double width, int dimension)
{
  return dimension == 2 ? kn*width*width/12. : kn*width*width/16.;
}

// Normal force that gives the contact bending capacity: max(Fn,0) unbonded,
// Fn + t_cap bonded (t_cap: tension the bond carries at zero shear).
inline double effective_normal_force(double fn, bool bonded, double tensile_capacity)
{
  return bonded ? std::max(fn + tensile_capacity, 0.) : std::max(fn, 0.);
}

// Largest rolling moment: (w/2)*Fn_eff.
inline double moment_limit(double width, double fn_eff)
{
  return 0.5*width*std::max(fn_eff, 0.);
}

struct RollingStep {
  double moment[3];  // updated elastic (spring) moment, stored in the history
  double total[3];   // moment acting on the contact (spring plus damping)
  bool capped;       // the plastic cap acted this step
};

// moment_old: spring moment of the previous step; normal: unit contact
// normal; rolling_rate: relative angular velocity omega_i - omega_j;
// dt: time step; k_roll: rolling stiffness; limit: moment_limit(); damping:
// viscous rolling damping (N*m*s/rad, 0 = none), acting only below the cap.
// The rolling part of the rate is its component in the tangent plane
// (torsion about the normal is not resisted). The old moment is carried
// into the current tangent plane by projection, which can only shrink it;
// the cap scales the moment by a factor in [0,1]: it never flips the sign
// or grows a moment.
inline RollingStep rolling_step(const double moment_old[3], const double normal[3],
                                const double rolling_rate[3], double dt, double k_roll,
                                double limit, double damping)
{
  RollingStep s;
  const double mn = moment_old[0]*normal[0] + moment_old[1]*normal[1] + moment_old[2]*normal[2];
  const double wn = rolling_rate[0]*normal[0] + rolling_rate[1]*normal[1] + rolling_rate[2]*normal[2];
  double rate_t[3];
  for (int k = 0; k < 3; k++) {
    rate_t[k] = rolling_rate[k] - wn*normal[k];
    s.moment[k] = moment_old[k] - mn*normal[k] + k_roll*dt*rate_t[k];
  }
  // the cap decided on squares: only a capped moment needs its magnitude
  const double mag_sq = s.moment[0]*s.moment[0] + s.moment[1]*s.moment[1] +
                        s.moment[2]*s.moment[2];
  s.capped = mag_sq > limit*limit;
  if (s.capped) {
    const double scale = limit/std::sqrt(mag_sq);
    for (int k = 0; k < 3; k++) s.moment[k] *= scale;
  }
  for (int k = 0; k < 3; k++)
    s.total[k] = s.capped ? s.moment[k] : s.moment[k] + damping*rate_t[k];
  if (!s.capped && damping > 0.) {
    // damping may not push the total past the cap either
    const double tmag_sq = s.total[0]*s.total[0] + s.total[1]*s.total[1] +
                           s.total[2]*s.total[2];
    if (tmag_sq > limit*limit) {
      const double scale = limit/std::sqrt(tmag_sq);
      for (int k = 0; k < 3; k++) s.total[k] *= scale;
    }
  }
  return s;
}

// The planar case (dimension 2): the normal lies in the plane and only the
// out-of-plane spin rolls, so the moment has its z component alone. The
// same step as rolling_step on that component, bit for bit (the same
// squares decide the cap; sqrt(m*m) is |m| exactly), without the 3D work.
struct PlanarRollingStep {
  double moment;  // updated elastic moment about z
  double total;   // spring plus damping
  bool capped;
};

inline PlanarRollingStep rolling_step_planar(double moment_old, double rolling_rate, double dt,
                                             double k_roll, double limit, double damping)
{
  PlanarRollingStep s;
  s.moment = moment_old + k_roll*dt*rolling_rate;
  s.capped = s.moment*s.moment > limit*limit;
  if (s.capped) s.moment *= limit/std::fabs(s.moment);
  s.total = s.capped ? s.moment : s.moment + damping*rolling_rate;
  if (!s.capped && damping > 0. && s.total*s.total > limit*limit)
    s.total *= limit/std::fabs(s.total);
  return s;
}

}  // namespace SlakingRolling

#endif
