/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    An intact bond on its two atoms: the kinematics at its contact point
    from the atoms' state, and its force and torques on both atoms from
    bond_step's result. Together with bond_step (bond_step_kernel.h) they
    are a bond's whole step, in contact and at a gap alike: what pair_loop
    bonded runs for an intact bond (cohesion bond/linear's intact_bond_step),
    what bench/bond_list.h steps, and what tests/unit/test_bond_pair.cpp
    checks. Pure: no LIGGGHTS includes, no side effects.

    Signs as bond_step_kernel.h: delta = x_i - x_j, en = delta/r points from
    j to i; the contact point is the middle of the overlap (or gap), at cri
    from i's centre and crj from j's. DIM 2: a planar pair (z of positions,
    velocities and the normal, x and y of omega are zero): the 3D lines
    without their zero terms.
------------------------------------------------------------------------- */

#ifndef SLAKING_BOND_PAIR_KERNEL_H
#define SLAKING_BOND_PAIR_KERNEL_H

#include "bond_step_kernel.h"

namespace SlakingBond {

// What an intact bond's step reads of its two atoms, its history apart: the
// kinematics at its contact point and the contact point's distance from each
// centre. pair_loop bonded fills these for all of an atom's bonds before any
// of them steps (cohesion bond/linear's intact_kinematics): a bond's square
// root and division then overlap with the other bonds' work instead of
// lengthening its own chain of dependent operations.
struct PairContact {
  BondKinematics k;
  double cri, crj;
};

// The contact point of a pair at distance r (overlap = radi + radj - r, < 0
// a gap): en, vn and vt at the contact point into k, and cri, crj.
template<int DIM>
inline __attribute__((always_inline))
void pair_kinematics(const double *delta, double r, double overlap, double radi, double radj,
                     const double *vi, const double *vj, const double *wi, const double *wj,
                     BondKinematics &k, double &cri, double &crj)
{
  const double rinv = 1./r;
  for (int c = 0; c < DIM; c++) k.en[c] = delta[c]*rinv;
  k.overlap = overlap;
  cri = radi - 0.5*overlap;
  crj = radj - 0.5*overlap;
  if (DIM == 2) {
    // 0 - a*b is -(a*b) exactly: the 3D lines' zero terms dropped
    k.en[2] = 0.;
    const double vr[2] = { vi[0]-vj[0], vi[1]-vj[1] };
    k.vn = vr[0]*k.en[0] + vr[1]*k.en[1];
    const double wr_z = (cri*wi[2] + crj*wj[2])*rinv;
    k.vt[0] = vr[0] - k.vn*k.en[0] + delta[1]*wr_z;
    k.vt[1] = vr[1] - k.vn*k.en[1] - delta[0]*wr_z;
    k.vt[2] = 0.;
  } else {
    const double vr[3] = { vi[0]-vj[0], vi[1]-vj[1], vi[2]-vj[2] };
    k.vn = vr[0]*k.en[0] + vr[1]*k.en[1] + vr[2]*k.en[2];
    double wr[3];
    for (int c = 0; c < 3; c++) wr[c] = (cri*wi[c] + crj*wj[c])*rinv;
    k.vt[0] = vr[0] - k.vn*k.en[0] - (delta[2]*wr[1] - delta[1]*wr[2]);
    k.vt[1] = vr[1] - k.vn*k.en[1] - (delta[0]*wr[2] - delta[2]*wr[0]);
    k.vt[2] = vr[2] - k.vn*k.en[2] - (delta[1]*wr[0] - delta[0]*wr[1]);
  }
}

// What a bond does to its atoms: force on i (j gets -force), torques on each.
// DIM 2: force in the plane, torque about z; the other components are 0.
struct PairForces {
  double force[3];
  double torque_i[3], torque_j[3];
};

// fn along en (no lever arm), ft in the tangent plane: its torques about the
// contact point.
template<int DIM>
inline __attribute__((always_inline))
PairForces pair_forces(const double *en, double fn, double ftx, double fty, double ftz,
                       double cri, double crj)
{
  PairForces p;
  if (DIM == 2) {
    const double tor_z = en[0]*fty - en[1]*ftx;
    p.force[0] = fn*en[0] + ftx;
    p.force[1] = fn*en[1] + fty;
    p.force[2] = 0.;
    p.torque_i[0] = p.torque_i[1] = p.torque_j[0] = p.torque_j[1] = 0.;
    p.torque_i[2] = -cri*tor_z;
    p.torque_j[2] = -crj*tor_z;
    return p;
  }
  const double ex = en[0], ey = en[1], ez = en[2];
  const double tor_x = ey*ftz - ez*fty, tor_y = ez*ftx - ex*ftz, tor_z = ex*fty - ey*ftx;
  p.force[0] = fn*ex + ftx;
  p.force[1] = fn*ey + fty;
  p.force[2] = fn*ez + ftz;
  p.torque_i[0] = -cri*tor_x; p.torque_i[1] = -cri*tor_y; p.torque_i[2] = -cri*tor_z;
  p.torque_j[0] = -crj*tor_x; p.torque_j[1] = -crj*tor_y; p.torque_j[2] = -crj*tor_z;
  return p;
}

}  // namespace SlakingBond

#endif
