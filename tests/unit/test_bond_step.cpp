// Unit tests of one bond step (bond_step_kernel.h): the kernel that the bond law
// runs for bonds in contact and at a gap alike.
#include <gtest/gtest.h>

#include <cmath>

#include "bond_step_kernel.h"

using namespace SlakingBond;

namespace {

const double KN = 1e8, KT = 2.5e7;

BondParams params(Envelope e = ENVELOPE_SHIFTED, double t = 100., double c = 50., double mu = 0.5)
{
  BondParams p;
  p.envelope.tensile_strength = t;
  p.envelope.shear_strength = c;
  p.envelope.friction = mu;
  p.envelope.envelope = e;
  p.kn = KN;
  p.kt = KT;
  return p;
}

// a pair along x, sliding along y at vt, approaching or separating at vn
BondKinematics motion(double overlap, double vt = 0., double vn = 0., double dt = 1e-7)
{
  BondKinematics k;
  k.overlap = overlap;
  k.vn = vn;
  k.vt[0] = 0.; k.vt[1] = vt; k.vt[2] = 0.;
  k.en[0] = 1.; k.en[1] = 0.; k.en[2] = 0.;
  k.gamma_n = 0.;
  k.gamma_t = 0.;
  k.dt = dt;
  return k;
}

BondMemory at_rest(double ref_overlap = 0., double shear_y = 0.)
{
  BondMemory m;
  m.ref_overlap = ref_overlap;
  m.shear[0] = 0.; m.shear[1] = shear_y; m.shear[2] = 0.;
  return m;
}

}  // namespace

TEST(BondStep, NormalForceIsLinearAboutTheReference)
{
  // formed at a gap of 1 um: stress-free there, in tension beyond it
  const BondStepResult r = bond_step(params(), at_rest(-1e-6), motion(-1.5e-6));
  EXPECT_EQ(r.state, BOND_INTACT);
  EXPECT_DOUBLE_EQ(r.fn_elastic, KN*(-0.5e-6));
}

TEST(BondStep, ShearSpringIsIncrementalAndTheForceOpposesIt)
{
  const double vt = 0.01, dt = 1e-7;
  BondMemory m = at_rest(0., 2e-7);
  const BondStepResult r = bond_step(params(), m, motion(1e-8, vt, 0., dt));
  EXPECT_DOUBLE_EQ(r.shear[1], 2e-7 + vt*dt);
  EXPECT_DOUBLE_EQ(r.ft[1], -KT*(2e-7 + vt*dt));
  EXPECT_EQ(r.ft[0], 0.);
  // a pass that may not change state (dt = 0) reproduces the stored spring
  const BondStepResult same = bond_step(params(), m, motion(1e-8, vt, 0., 0.));
  EXPECT_EQ(same.shear[1], 2e-7);
}

TEST(BondStep, SpringIsRotatedIntoTheTangentPlane)
{
  BondMemory m = at_rest();
  m.shear[0] = 1e-7;  // along the new normal: no shear left
  m.shear[1] = 2e-7;
  const BondStepResult r = bond_step(params(), m, motion(0., 0., 0., 1e-7));
  EXPECT_NEAR(r.shear[0], 0., 1e-22);
  EXPECT_DOUBLE_EQ(r.shear[1], 2e-7);
}

TEST(BondStep, DampingIsReturnedApartFromTheSpring)
{
  BondKinematics k = motion(-1e-7, 0.02, 0.3);
  k.gamma_n = 5.;
  k.gamma_t = 2.;
  const BondStepResult r = bond_step(params(), at_rest(), k);
  EXPECT_DOUBLE_EQ(r.fn_damping, -5.*0.3);
  EXPECT_DOUBLE_EQ(r.ft[1], -KT*(0.02*1e-7) - 2.*0.02);
}

TEST(BondStep, BreaksInTensionAtTheTensileStrength)
{
  // t_mu = 100 N, kn = 1e8: the break is at a gap of 1 um, to 1e-12 relative
  const double reach = 100./KN;
  EXPECT_EQ(bond_step(params(), at_rest(), motion(-reach*(1. - 1e-12))).state, BOND_INTACT);
  const BondStepResult r = bond_step(params(), at_rest(), motion(-reach*(1. + 1e-12)));
  EXPECT_EQ(r.state, BOND_BROKEN_TENSION);
  EXPECT_EQ(r.fn_elastic, 0.);
  EXPECT_EQ(r.ft[1], 0.);
  EXPECT_EQ(r.shear[1], 0.);
}

TEST(BondStep, ShearBreakInCompressionHandsOverTheCoulombSpring)
{
  // Fn = 40 N in contact: shifted limit 50 + 0.5*(40 + 100) = 120 N
  const double overlap = 40./KN;
  const double limit = 120., s = limit/KT;
  EXPECT_EQ(bond_step(params(), at_rest(0., s*(1. - 1e-9)), motion(overlap, 0., 0., 0.)).state,
            BOND_INTACT);
  const BondStepResult r = bond_step(params(), at_rest(0., s*(1. + 1e-9)), motion(overlap, 0., 0., 0.));
  EXPECT_EQ(r.state, BOND_BROKEN_SHEAR);
  EXPECT_DOUBLE_EQ(r.fn_elastic, 40.);
  EXPECT_NEAR(KT*r.shear[1], 0.5*40., 1e-9);  // capped at mu*Fn for the frictional contact
  EXPECT_EQ(r.ft[1], 0.);  // the frictional contact applies it, not the bond
}

TEST(BondStep, ShearBreakAtAGapLeavesNothing)
{
  const double overlap = -20./KN;  // Fn = -20 N: limit 50 + 0.5*80 = 90 N
  const BondStepResult r = bond_step(params(), at_rest(0., 91./KT), motion(overlap, 0., 0., 0.));
  EXPECT_EQ(r.state, BOND_BROKEN_SHEAR);
  EXPECT_EQ(r.fn_elastic, 0.);
  EXPECT_EQ(r.shear[1], 0.);
}

TEST(BondStep, SquaredTestAgreesWithTheEnvelopeEverywhere)
{
  // the kernel decides intact bonds on squares: it must agree with evaluate_bond
  for (int e = 0; e < 3; e++)
    for (int i = -12; i <= 12; i++)
      for (int j = 0; j <= 30; j++) {
        const BondParams p = params(Envelope(e));
        const double fn = 12.5*i, ft = 7.3*j;
        const BondStepResult r = bond_step(p, at_rest(0., ft/KT), motion(fn/KN, 0., 0., 0.));
        const BondVerdict v = evaluate_bond(p.envelope, fn, ft, fn < 0.);
        EXPECT_EQ(r.state, v.state) << "envelope " << e << " fn " << fn << " ft " << ft;
        if (v.state == BOND_INTACT)
          EXPECT_NEAR(KT*r.shear[1], v.shear_scale*ft, 1e-9*(1. + ft));
      }
}

TEST(BondStep, SlipEnvelopeCapsTheSpringAndKeepsTheBond)
{
  const BondStepResult r = bond_step(params(ENVELOPE_SLIP), at_rest(0., 1000./KT),
                                     motion(30./KN, 0., 0., 0.));
  EXPECT_EQ(r.state, BOND_INTACT);
  EXPECT_NEAR(-r.ft[1], 50. + 0.5*30., 1e-9);
  EXPECT_NEAR(KT*r.shear[1], 50. + 0.5*30., 1e-9);
}

// A planar pair (dimension 2): bond_step<2> is bond_step<3> on zero z components,
// bit for bit, in every regime: intact, at the limit, broken in tension and in shear.
TEST(BondStep, PlanarStepIsTheThreeDimensionalStepBitForBit)
{
  const double angles[3] = {0.4, 1.9, -2.6};
  const double overlaps[4] = {2e-7, 0., -4e-7, -2e-6};
  const double slips[4] = {0., 0.3, -2., 40.};
  const double springs[3] = {0., 3e-7, -2.5e-6};
  int broken = 0, intact = 0;
  for (double a : angles)
    for (double overlap : overlaps)
      for (double vt : slips)
        for (double spring : springs) {
          const double en[2] = {std::cos(a), std::sin(a)};
          BondKinematics k = motion(overlap, 0., 0.05);
          k.en[0] = en[0]; k.en[1] = en[1]; k.en[2] = 0.;
          k.vt[0] = -vt*en[1]; k.vt[1] = vt*en[0]; k.vt[2] = 0.;
          k.gamma_n = 3.; k.gamma_t = 1.5;
          BondMemory m = at_rest(-1e-7);
          m.shear[0] = -spring*en[1]; m.shear[1] = spring*en[0]; m.shear[2] = 0.;
          const BondStepResult r3 = bond_step<3>(params(), m, k);
          const BondStepResult r2 = bond_step<2>(params(), m, k);
          EXPECT_EQ(r2.state, r3.state);
          EXPECT_EQ(r2.fn_elastic, r3.fn_elastic);
          EXPECT_EQ(r2.fn_damping, r3.fn_damping);
          for (int c = 0; c < 3; c++) {
            EXPECT_EQ(r2.ft[c], r3.ft[c]);
            EXPECT_EQ(r2.shear[c], r3.shear[c]);
          }
          (r3.state == BOND_INTACT ? intact : broken)++;
        }
  EXPECT_GT(intact, 10);
  EXPECT_GT(broken, 10);
}
