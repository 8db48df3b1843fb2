// Unit tests of a bond on its two atoms (bond_pair_kernel.h): the kinematics at the
// contact point and the force and torques on both atoms, as pair_loop bonded runs them.
#include <gtest/gtest.h>

#include <cmath>

#include "bond_pair_kernel.h"

using namespace SlakingBond;

namespace {

const double RADI = 0.6e-3, RADJ = 0.4e-3;

struct Pair {
  double delta[3], r, overlap;
  double vi[3], vj[3], wi[3], wj[3];
};

// i at distance r from j along the unit vector e, at rest
Pair pair_along(const double *e, double r)
{
  Pair p = {};
  for (int c = 0; c < 3; c++) p.delta[c] = e[c]*r;
  p.r = r;
  p.overlap = RADI + RADJ - r;
  return p;
}

template<int DIM>
BondKinematics kinematics(const Pair &p, double &cri, double &crj)
{
  BondKinematics k;
  pair_kinematics<DIM>(p.delta, p.r, p.overlap, RADI, RADJ, p.vi, p.vj, p.wi, p.wj, k, cri, crj);
  return k;
}

void cross(const double *a, const double *b, double *out)
{
  out[0] = a[1]*b[2] - a[2]*b[1];
  out[1] = a[2]*b[0] - a[0]*b[2];
  out[2] = a[0]*b[1] - a[1]*b[0];
}

}  // namespace

TEST(BondPair, ContactPointIsTheMiddleOfTheOverlapOrGap)
{
  const double ex[3] = { 1., 0., 0. };
  for (double r : { 0.999e-3, 1.001e-3 }) {  // 1 um overlap, 1 um gap
    double cri, crj;
    const BondKinematics k = kinematics<3>(pair_along(ex, r), cri, crj);
    EXPECT_DOUBLE_EQ(k.overlap, 1e-3 - r);
    EXPECT_DOUBLE_EQ(cri, RADI - 0.5*(1e-3 - r));
    EXPECT_DOUBLE_EQ(crj, RADJ - 0.5*(1e-3 - r));
    EXPECT_DOUBLE_EQ(cri + crj, r);
    EXPECT_DOUBLE_EQ(k.en[0], 1.);
  }
}

TEST(BondPair, SeparationIsNormalAndSlidingAndSpinAreTangential)
{
  const double ex[3] = { 1., 0., 0. };
  Pair p = pair_along(ex, 0.999e-3);
  p.vi[0] = 0.3;   // separating
  p.vj[1] = -0.2;  // i slides +y relative to j
  p.wi[2] = 50.;   // i spins about z: its contact point (at -cri x) moves -y
  p.wj[2] = -20.;  // j spins the other way: its contact point (at +crj x) moves -y
  double cri, crj;
  const BondKinematics k = kinematics<3>(p, cri, crj);
  EXPECT_DOUBLE_EQ(k.vn, 0.3);
  EXPECT_NEAR(k.vt[0], 0., 1e-15);
  // the contact points' velocities, v + omega x lever: i's -50 cri, j's -0.2 - 20 crj
  EXPECT_NEAR(k.vt[1], -50.*cri - (-0.2 - 20.*crj), 1e-15);
  EXPECT_NEAR(k.vt[2], 0., 1e-15);
}

TEST(BondPair, PlanarPairIsThe3DPairBitForBit)
{
  const double e[3] = { 0.6, -0.8, 0. };
  Pair p = pair_along(e, 0.9995e-3);
  p.vi[0] = 0.1; p.vi[1] = -0.05;
  p.vj[0] = -0.02; p.vj[1] = 0.07;
  p.wi[2] = 33.; p.wj[2] = -7.;
  double cri2, crj2, cri3, crj3;
  const BondKinematics k2 = kinematics<2>(p, cri2, crj2);
  const BondKinematics k3 = kinematics<3>(p, cri3, crj3);
  EXPECT_EQ(cri2, cri3);
  EXPECT_EQ(crj2, crj3);
  EXPECT_EQ(k2.vn, k3.vn);
  for (int c = 0; c < 3; c++) {
    EXPECT_EQ(k2.en[c], k3.en[c]);
    EXPECT_EQ(k2.vt[c], k3.vt[c]);
  }
  const PairForces f2 = pair_forces<2>(k2.en, 3.5, 0.4, 0.3, 0., cri2, crj2);
  const PairForces f3 = pair_forces<3>(k3.en, 3.5, 0.4, 0.3, 0., cri3, crj3);
  for (int c = 0; c < 3; c++) {
    EXPECT_EQ(f2.force[c], f3.force[c]);
    EXPECT_EQ(f2.torque_i[c], f3.torque_i[c]) << c;
    EXPECT_EQ(f2.torque_j[c], f3.torque_j[c]) << c;
  }
}

TEST(BondPair, ForceIsNormalPlusShearAndTorquesActAtTheContactPoint)
{
  const double e[3] = { 0., 0.6, 0.8 };
  const double fn = -2.5, ft[3] = { 1.5, 0.8, -0.6 };  // tension; ft in the tangent plane
  const double cri = 0.59e-3, crj = 0.41e-3;
  const PairForces f = pair_forces<3>(e, fn, ft[0], ft[1], ft[2], cri, crj);
  double lever[3], moment[3];
  for (int c = 0; c < 3; c++) {
    EXPECT_DOUBLE_EQ(f.force[c], fn*e[c] + ft[c]);
    lever[c] = -cri*e[c];  // the contact point from i's centre
  }
  cross(lever, f.force, moment);
  for (int c = 0; c < 3; c++) EXPECT_NEAR(f.torque_i[c], moment[c], 1e-17);
  for (int c = 0; c < 3; c++) lever[c] = crj*e[c];  // from j's centre; j gets -force
  const double minus_force[3] = { -f.force[0], -f.force[1], -f.force[2] };
  cross(lever, minus_force, moment);
  for (int c = 0; c < 3; c++) EXPECT_NEAR(f.torque_j[c], moment[c], 1e-17);
}

TEST(BondPair, AngularMomentumIsConserved)
{
  // about the origin: x_i x F + x_j x (-F) + torque_i + torque_j = 0, since cri + crj = r
  const double e[3] = { 0.48, 0.6, 0.64 };
  const Pair p = pair_along(e, 0.9993e-3);
  const double xj[3] = { 0.01, -0.02, 0.005 };
  double xi[3];
  for (int c = 0; c < 3; c++) xi[c] = xj[c] + p.delta[c];
  double cri, crj;
  const BondKinematics k = kinematics<3>(p, cri, crj);
  const double ft[3] = { 0.6, -0.48, 0. };  // e . ft = 0.288 - 0.288 = 0
  const PairForces f = pair_forces<3>(k.en, 4.2, ft[0], ft[1], ft[2], cri, crj);
  double about_i[3], about_j[3];
  const double minus_force[3] = { -f.force[0], -f.force[1], -f.force[2] };
  cross(xi, f.force, about_i);
  cross(xj, minus_force, about_j);
  for (int c = 0; c < 3; c++)
    EXPECT_NEAR(about_i[c] + about_j[c] + f.torque_i[c] + f.torque_j[c], 0., 1e-15);
}
