/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    The bond list of issue 25's design, as its floor: intact bonds kept in
    structure-of-arrays form (sorted by i) and stepped in one loop with our
    pure kernels (bond_pair_kernel.h, bond_step_kernel.h,
    rolling_resistance_kernel.h), no neighbour list, no LIGGGHTS. One bond's
    step is pair_loop bonded's for an intact bond (cohesion bond/linear's
    intact_bond_step): the kinematics at the contact point, bond_step, the
    force and torques on both atoms, and for the paper's law the rolling
    step of rolling_friction bond/width. bench/bond_list_floor.cpp measures it.
------------------------------------------------------------------------- */

#ifndef SLAKING_BOND_LIST_H
#define SLAKING_BOND_LIST_H

#include <cmath>
#include <vector>
#include "bond_pair_kernel.h"
#include "bond_step_kernel.h"
#include "rolling_resistance_kernel.h"

namespace SlakingBondList {

// What the bonds of one type pair share.
struct BondLaw {
  SlakingBond::BondParams bond;
  double gamma_n, gamma_t;    // hooke/stiffness' gamman, gammat: per unit m*, N*s/m/kg
  double tensile_capacity;    // tension carried at zero shear: bond/width's Fn_eff offset
  double rolling_width_ratio; // b of bond/width: w = b*Dbar
  double rolling_damping;     // N*m*s/rad, 0 = none
};

// The per-atom arrays as LIGGGHTS keeps them (atom->x etc. are contiguous
// [n][3] blocks), flat; ghosts follow the local atoms.
struct Atoms {
  const double *x, *v, *omega, *radius, *rmass;
  double *f, *torque;
};

// Intact bonds, one entry per pair, sorted by i; j may be a ghost. Only a
// formation or a break changes the list (not modelled here: the floor's
// scene keeps every bond).
struct BondList {
  std::vector<int> i, j;
  std::vector<int> law;                        // index into the type pairs' laws
  std::vector<double> ref_overlap;             // overlap at which the bond is stress-free (<= 0)
  std::vector<double> shear_x, shear_y, shear_z;  // shear spring, m
  std::vector<double> roll_x, roll_y, roll_z;  // rolling spring moment, N*m (paper's law)

  int size() const { return static_cast<int>(i.size()); }

  void add(int atom_i, int atom_j, int law_index, double ref)
  {
    i.push_back(atom_i);
    j.push_back(atom_j);
    law.push_back(law_index);
    ref_overlap.push_back(ref);
    for (std::vector<double> *s : { &shear_x, &shear_y, &shear_z, &roll_x, &roll_y, &roll_z })
      s->push_back(0.);
  }
};

// One force pass over the list: adds every bond's forces and torques to
// a.f and a.torque (each bond once: Newton's third law on both atoms).
// dt_history: the time step, or 0 in a pass that must not change the
// springs (LIGGGHTS' setup pass). ROLLING: the paper's law (bond/width).
// Returns the number of bonds that broke; their forces are left out (the
// design hands such a pair to the neighbour list).
template<bool ROLLING>
__attribute__((noinline))
int step_bonds(BondList &bonds, const std::vector<BondLaw> &laws, const Atoms &a,
               double dt_history)
{
  // restrict: the stores into f and torque cannot change the atoms' state,
  // so nothing is reloaded after them
  const double * __restrict const x = a.x;
  const double * __restrict const v = a.v;
  const double * __restrict const omega = a.omega;
  const double * __restrict const radius = a.radius;
  const double * __restrict const rmass = a.rmass;
  double * __restrict const f = a.f;
  double * __restrict const torque = a.torque;
  const int * __restrict const bi = bonds.i.data();
  const int * __restrict const bj = bonds.j.data();
  const int * __restrict const blaw = bonds.law.data();
  const double * __restrict const ref = bonds.ref_overlap.data();
  double * __restrict const sx = bonds.shear_x.data();
  double * __restrict const sy = bonds.shear_y.data();
  double * __restrict const sz = bonds.shear_z.data();
  double * __restrict const mx = bonds.roll_x.data();
  double * __restrict const my = bonds.roll_y.data();
  double * __restrict const mz = bonds.roll_z.data();
  const BondLaw * const law_of = laws.data();
  int broken = 0;

  const int n = bonds.size();
  for (int b = 0; b < n; b++) {
    const int i = bi[b], j = bj[b];
    const BondLaw &law = law_of[blaw[b]];

    // the kinematics at the contact point (bond_pair_kernel.h), en from j to i
    const double delta[3] = { x[3*i] - x[3*j], x[3*i + 1] - x[3*j + 1], x[3*i + 2] - x[3*j + 2] };
    const double r = std::sqrt(delta[0]*delta[0] + delta[1]*delta[1] + delta[2]*delta[2]);
    const double radi = radius[i], radj = radius[j];
    SlakingBond::BondKinematics k;
    double cri, crj;
    SlakingBond::pair_kinematics<3>(delta, r, radi + radj - r, radi, radj, &v[3*i], &v[3*j],
                                    &omega[3*i], &omega[3*j], k, cri, crj);
    // the normal model's damping, m* applied (hooke/stiffness, not absolute)
    const double mi = rmass[i], mj = rmass[j];
    const double meff = mi*mj/(mi + mj);
    k.gamma_n = meff*law.gamma_n;
    k.gamma_t = meff*law.gamma_t;
    k.dt = dt_history;

    SlakingBond::BondMemory m;
    m.ref_overlap = ref[b];
    m.shear[0] = sx[b]; m.shear[1] = sy[b]; m.shear[2] = sz[b];
    const SlakingBond::BondStepResult s = SlakingBond::bond_step<3>(law.bond, m, k);
    if (s.state != SlakingBond::BOND_INTACT) {
      broken++;
      continue;
    }
    sx[b] = s.shear[0]; sy[b] = s.shear[1]; sz[b] = s.shear[2];

    // the force along en plus the shear force, torques about the contact point
    const SlakingBond::PairForces p = SlakingBond::pair_forces<3>(
        k.en, s.fn_elastic + s.fn_damping, s.ft[0], s.ft[1], s.ft[2], cri, crj);
    f[3*i] += p.force[0]; f[3*i + 1] += p.force[1]; f[3*i + 2] += p.force[2];
    f[3*j] -= p.force[0]; f[3*j + 1] -= p.force[1]; f[3*j + 2] -= p.force[2];
    double ti_x = p.torque_i[0], ti_y = p.torque_i[1], ti_z = p.torque_i[2];
    double tj_x = p.torque_j[0], tj_y = p.torque_j[1], tj_z = p.torque_j[2];

    if (ROLLING) {
      // rolling_friction bond/width on an intact bond (BondWidthRolling::step)
      const double fn_eff = SlakingRolling::effective_normal_force(
          s.fn_elastic, true, law.tensile_capacity);
      const double dbar = SlakingRolling::mean_diameter(2.*radi, 2.*radj, false);
      const double w = SlakingRolling::virtual_width(law.rolling_width_ratio, dbar);
      const double k_roll = SlakingRolling::default_rolling_stiffness(law.bond.kn, w, 3);
      const double limit = SlakingRolling::moment_limit(w, fn_eff);
      const double moment_old[3] = { mx[b], my[b], mz[b] };
      const double rate[3] = { omega[3*i] - omega[3*j], omega[3*i + 1] - omega[3*j + 1],
                               omega[3*i + 2] - omega[3*j + 2] };
      const SlakingRolling::RollingStep roll = SlakingRolling::rolling_step(
          moment_old, k.en, rate, dt_history, k_roll, limit, law.rolling_damping);
      mx[b] = roll.moment[0]; my[b] = roll.moment[1]; mz[b] = roll.moment[2];
      ti_x -= roll.total[0]; ti_y -= roll.total[1]; ti_z -= roll.total[2];
      tj_x += roll.total[0]; tj_y += roll.total[1]; tj_z += roll.total[2];
    }
    torque[3*i] += ti_x; torque[3*i + 1] += ti_y; torque[3*i + 2] += ti_z;
    torque[3*j] += tj_x; torque[3*j + 1] += tj_y; torque[3*j + 2] += tj_z;
  }
  return broken;
}

}  // namespace SlakingBondList

#endif
