// Unit tests of the linear contact bond envelopes (bond_envelope_kernel.h).
#include <gtest/gtest.h>

#include "bond_envelope_kernel.h"

using namespace SlakingBond;

namespace {

EnvelopeParams params(Envelope e, double t = 100., double c = 50., double mu = 0.5)
{
  EnvelopeParams p;
  p.tensile_strength = t;
  p.shear_strength = c;
  p.friction = mu;
  p.envelope = e;
  return p;
}

}  // namespace

TEST(BondEnvelope, ShiftedLimitIsFrictionLineFromTensionCutoff)
{
  const EnvelopeParams p = params(ENVELOPE_SHIFTED);
  EXPECT_DOUBLE_EQ(shear_limit(p, 0.), 50. + 0.5*100.);
  EXPECT_DOUBLE_EQ(shear_limit(p, -100.), 50.);
  EXPECT_DOUBLE_EQ(shear_limit(p, 200.), 50. + 0.5*300.);
}

TEST(BondEnvelope, ShiftedGivesStrengthWithoutCohesion)
{
  // the paper's compression runs use c_mu = 0: strength must come from t_mu
  const EnvelopeParams p = params(ENVELOPE_SHIFTED, 100., 0.);
  EXPECT_EQ(evaluate_bond(p, 0., 49., false).state, BOND_INTACT);
  EXPECT_EQ(evaluate_bond(p, 0., 51., false).state, BOND_BROKEN_SHEAR);
  EXPECT_EQ(evaluate_bond(p, -50., 24., true).state, BOND_INTACT);
}

TEST(BondEnvelope, TensionBreakZeroesBothForces)
{
  for (int e = 0; e < 3; e++) {
    const EnvelopeParams p = params(Envelope(e));
    const BondVerdict ok = evaluate_bond(p, -99.999, 0., true);
    EXPECT_EQ(ok.state, BOND_INTACT);  // c/mu = t here: the cut-off line ends at -t too
    const BondVerdict v = evaluate_bond(p, -100.001, 0., true);
    EXPECT_EQ(v.state, BOND_BROKEN_TENSION);
    EXPECT_EQ(v.normal_scale, 0.);
    EXPECT_EQ(v.shear_scale, 0.);
  }
}

TEST(BondEnvelope, ShearBreakInCompressionKeepsFnAndCapsFt)
{
  const EnvelopeParams p = params(ENVELOPE_SHIFTED);
  const double fn = 40.;
  const double ft = shear_limit(p, fn)*1.001;  // 120.12
  const BondVerdict v = evaluate_bond(p, fn, ft, false);
  EXPECT_EQ(v.state, BOND_BROKEN_SHEAR);
  EXPECT_EQ(v.normal_scale, 1.);
  EXPECT_NEAR(v.shear_scale*ft, 0.5*fn, 1e-12);
}

TEST(BondEnvelope, ShearBreakInTensionOrAtGapZeroesForces)
{
  const EnvelopeParams p = params(ENVELOPE_SHIFTED);
  BondVerdict v = evaluate_bond(p, -40., shear_limit(p, -40.) + 1., true);
  EXPECT_EQ(v.state, BOND_BROKEN_SHEAR);
  EXPECT_EQ(v.normal_scale, 0.);
  EXPECT_EQ(v.shear_scale, 0.);
  // compression at a gap (a gap bond): still a break at a gap
  v = evaluate_bond(p, 10., shear_limit(p, 10.) + 1., true);
  EXPECT_EQ(v.normal_scale, 0.);
  EXPECT_EQ(v.shear_scale, 0.);
}

TEST(BondEnvelope, CutoffEnvelopeIsPfcForm)
{
  const EnvelopeParams p = params(ENVELOPE_CUTOFF);
  EXPECT_DOUBLE_EQ(shear_limit(p, 20.), 50. + 10.);
  EXPECT_EQ(evaluate_bond(p, 20., 59.9, false).state, BOND_INTACT);
  EXPECT_EQ(evaluate_bond(p, 20., 60.1, false).state, BOND_BROKEN_SHEAR);
  // below Fn = -c/mu = -100 nothing is left; here c/mu = t so t_cap = t
  EXPECT_DOUBLE_EQ(tensile_capacity_at_zero_shear(p), 100.);
  // without cohesion it has no tensile capacity at all
  const EnvelopeParams p0 = params(ENVELOPE_CUTOFF, 100., 0.);
  EXPECT_EQ(evaluate_bond(p0, -1e-9, 0., true).state, BOND_BROKEN_SHEAR);
  EXPECT_EQ(evaluate_bond(p0, 0., 0., false).state, BOND_INTACT);
  EXPECT_DOUBLE_EQ(tensile_capacity_at_zero_shear(p0), 0.);
  EXPECT_DOUBLE_EQ(tensile_capacity_at_zero_shear(params(ENVELOPE_CUTOFF, 100., 20.)), 40.);
}

TEST(BondEnvelope, SlipEnvelopeSlidesAndSurvives)
{
  const EnvelopeParams p = params(ENVELOPE_SLIP);
  BondVerdict v = evaluate_bond(p, 30., 1000., false);
  EXPECT_EQ(v.state, BOND_INTACT);
  EXPECT_NEAR(v.shear_scale*1000., 50. + 15., 1e-12);
  // in tension the cap is c_mu alone
  v = evaluate_bond(p, -60., 1000., true);
  EXPECT_EQ(v.state, BOND_INTACT);
  EXPECT_NEAR(v.shear_scale*1000., 50., 1e-12);
  EXPECT_EQ(v.normal_scale, 1.);
  // below the cap nothing changes
  v = evaluate_bond(p, 30., 10., false);
  EXPECT_EQ(v.shear_scale, 1.);
  EXPECT_EQ(evaluate_bond(p, -100.5, 0., true).state, BOND_BROKEN_TENSION);
  // zero cap with zero shear: no division by zero
  v = evaluate_bond(params(ENVELOPE_SLIP, 100., 0.), -10., 0., true);
  EXPECT_EQ(v.shear_scale, 1.);
}

TEST(BondEnvelope, TensileCapacityAtZeroShear)
{
  EXPECT_DOUBLE_EQ(tensile_capacity_at_zero_shear(params(ENVELOPE_SHIFTED, 70., 0.)), 70.);
  EXPECT_DOUBLE_EQ(tensile_capacity_at_zero_shear(params(ENVELOPE_SLIP, 70., 0.)), 70.);
  // frictionless cut-off envelope: the tension cut-off alone
  EXPECT_DOUBLE_EQ(tensile_capacity_at_zero_shear(params(ENVELOPE_CUTOFF, 70., 5., 0.)), 70.);
}
