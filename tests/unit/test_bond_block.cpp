// Unit tests of a block of intact 3D bonds in vector lanes (bond_block_kernel.h): the same
// bits as the scalar kernels that pair_loop bonded runs one bond at a time
// (pair_kinematics<3>, bond_step<3>, pair_forces<3>, rolling_step), compiled as pair_loop
// bonded compiles the lanes (AVX-512, no fused multiply-adds), and a block with
// a bond outside the envelope's fast test refused.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "bond_block_kernel.h"
#include "bond_pair_kernel.h"
#include "rolling_resistance_kernel.h"

using namespace SlakingBond;

namespace {

const int N = 16;

BlockLaw paper_law()
{
  BlockLaw law;
  law.kn = 1e7;
  law.kt = 2.5e6;
  law.tensile_strength = 100.;
  law.shear_strength = 50.;
  law.friction = 0.5;
  law.gamma_n = 1.3e5;
  law.gamma_t = 6.7e4;
  law.absolute_damping = false;
  law.rolling_width_ratio = 0.1;
  law.rolling_kn = 1e7;
  law.dt = 2e-7;
  return law;
}

// N bonds of 1 mm spheres at overlaps and gaps of up to 2 um, moving and spinning, their
// springs and moments loaded; moment_scale sets how many rolling caps act
BondBlock<N> random_block(unsigned seed, double moment_scale)
{
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1., 1.);
  BondBlock<N> b;
  std::memset(&b, 0, sizeof b);
  for (int q = 0; q < N; q++) {
    b.radi[q] = 0.5e-3*(1. + 0.1*u(rng));
    b.radj[q] = 0.5e-3*(1. + 0.1*u(rng));
    double e[3] = { u(rng), u(rng), u(rng) };
    const double norm = std::sqrt(e[0]*e[0] + e[1]*e[1] + e[2]*e[2]);
    const double r = b.radi[q] + b.radj[q] + 2e-6*u(rng);
    b.dx[q] = e[0]/norm*r; b.dy[q] = e[1]/norm*r; b.dz[q] = e[2]/norm*r;
    b.vrx[q] = 1e-3*u(rng); b.vry[q] = 1e-3*u(rng); b.vrz[q] = 1e-3*u(rng);
    b.wix[q] = u(rng); b.wiy[q] = u(rng); b.wiz[q] = u(rng);
    b.wjx[q] = u(rng); b.wjy[q] = u(rng); b.wjz[q] = u(rng);
    b.mi[q] = 1.4e-6*(1. + 0.3*u(rng));
    b.mj[q] = 1.4e-6*(1. + 0.3*u(rng));
    b.ref_overlap[q] = -1e-6*(1. + u(rng));
    b.tensile_capacity[q] = 100.;
    b.shear_x[q] = 1e-6*u(rng); b.shear_y[q] = 1e-6*u(rng); b.shear_z[q] = 1e-6*u(rng);
    b.moment_x[q] = moment_scale*u(rng);
    b.moment_y[q] = moment_scale*u(rng);
    b.moment_z[q] = moment_scale*u(rng);
  }
  return b;
}

// As pair_loop bonded compiles step_block_in_lanes
SLAKING_LANES_TARGET
bool step_in_lanes(const BlockLaw &law, BondBlock<N> &b)
{
  return bond_block_step<N, true>(law, b);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Bond q through the scalar kernels, as cohesion bond/linear's intact_bond_step and
// rolling_friction bond/width's moment_step run it; its results compared with the lanes'
void expect_scalar_equal(const BlockLaw &law, const BondBlock<N> &b, int q)
{
  const double delta[3] = { b.dx[q], b.dy[q], b.dz[q] };
  const double r = std::sqrt(delta[0]*delta[0] + delta[1]*delta[1] + delta[2]*delta[2]);
  const double vi[3] = { b.vrx[q], b.vry[q], b.vrz[q] }, vj[3] = { 0., 0., 0. };
  const double wi[3] = { b.wix[q], b.wiy[q], b.wiz[q] }, wj[3] = { b.wjx[q], b.wjy[q], b.wjz[q] };
  BondKinematics k;
  double cri, crj;
  pair_kinematics<3>(delta, r, b.radi[q] + b.radj[q] - r, b.radi[q], b.radj[q], vi, vj, wi, wj,
                     k, cri, crj);
  const double meff = b.mi[q]*b.mj[q]/(b.mi[q] + b.mj[q]);
  const double damping_mass = law.absolute_damping ? 1. : meff;  // intact_kinematics
  k.gamma_n = damping_mass*law.gamma_n;
  k.gamma_t = damping_mass*law.gamma_t;
  k.dt = law.dt;
  BondParams p;
  p.kn = law.kn;
  p.kt = law.kt;
  p.envelope.tensile_strength = law.tensile_strength;
  p.envelope.shear_strength = law.shear_strength;
  p.envelope.friction = law.friction;
  p.envelope.envelope = ENVELOPE_SHIFTED;
  BondMemory m;
  m.ref_overlap = b.ref_overlap[q];
  m.shear[0] = b.shear_x[q]; m.shear[1] = b.shear_y[q]; m.shear[2] = b.shear_z[q];
  const BondStepResult s = bond_step<3>(p, m, k);
  ASSERT_EQ(s.state, BOND_INTACT);
  PairForces out = pair_forces<3>(k.en, s.fn_elastic + s.fn_damping, s.ft[0], s.ft[1], s.ft[2],
                                  cri, crj);
  const double fn_eff = SlakingRolling::effective_normal_force(s.fn_elastic, true,
                                                               b.tensile_capacity[q]);
  const double w = SlakingRolling::virtual_width(
      law.rolling_width_ratio, SlakingRolling::mean_diameter(2.*b.radi[q], 2.*b.radj[q], false));
  const double moment_old[3] = { b.moment_x[q], b.moment_y[q], b.moment_z[q] };
  const double rate[3] = { wi[0] - wj[0], wi[1] - wj[1], wi[2] - wj[2] };
  const SlakingRolling::RollingStep roll = SlakingRolling::rolling_step(
      moment_old, k.en, rate, law.dt, SlakingRolling::default_rolling_stiffness(law.rolling_kn, w, 3),
      SlakingRolling::moment_limit(w, fn_eff), 0.);
  for (int d = 0; d < 3; d++) {
    out.torque_i[d] -= roll.total[d];
    out.torque_j[d] += roll.total[d];
  }
  const double lanes[] = { b.fx[q], b.fy[q], b.fz[q], b.tix[q], b.tiy[q], b.tiz[q], b.tjx[q],
                           b.tjy[q], b.tjz[q], b.new_shear_x[q], b.new_shear_y[q],
                           b.new_shear_z[q], b.fn_elastic[q], b.new_moment_x[q],
                           b.new_moment_y[q], b.new_moment_z[q] };
  const double scalar[] = { out.force[0], out.force[1], out.force[2], out.torque_i[0],
                            out.torque_i[1], out.torque_i[2], out.torque_j[0], out.torque_j[1],
                            out.torque_j[2], s.shear[0], s.shear[1], s.shear[2], s.fn_elastic,
                            roll.moment[0], roll.moment[1], roll.moment[2] };
  for (int c = 0; c < 16; c++)
    EXPECT_TRUE(same_bits(lanes[c], scalar[c])) << "bond " << q << ", output " << c << ": "
                                                << lanes[c] << " against " << scalar[c];
}

}  // namespace

TEST(BondBlock, LanesAreTheScalarKernelsBitForBit)
{
  if (!lanes_available()) GTEST_SKIP() << "this CPU has no AVX-512 (x86-64-v4)";
  BlockLaw law = paper_law();
  // damping per unit m* and absolute; small moments: no cap; large ones: every moment capped
  for (bool absolute : { false, true })
  for (double moment_scale : { 1e-9, 1e-2 })
    for (unsigned seed = 1; seed <= 20; seed++) {
      law.absolute_damping = absolute;
      law.gamma_n = absolute ? 0.2 : 1.3e5;
      law.gamma_t = absolute ? 0.1 : 6.7e4;
      BondBlock<N> b = random_block(seed, moment_scale);
      // the scalar kernels take v_i - v_j as v_i with v_j = 0: the same difference
      ASSERT_TRUE(step_in_lanes(law, b)) << "seed " << seed;
      for (int q = 0; q < N; q++) expect_scalar_equal(law, b, q);
    }
}

TEST(BondBlock, RollingCapActsInSomeLanesOnly)
{
  if (!lanes_available()) GTEST_SKIP() << "this CPU has no AVX-512 (x86-64-v4)";
  const BlockLaw law = paper_law();
  BondBlock<N> b = random_block(7, 1e-9);
  for (int q = 0; q < N; q += 2) { b.moment_x[q] = 1.; b.moment_y[q] = -1.; }  // far past the cap
  ASSERT_TRUE(step_in_lanes(law, b));
  for (int q = 0; q < N; q++) {
    expect_scalar_equal(law, b, q);
    const double mag = std::sqrt(b.new_moment_x[q]*b.new_moment_x[q] +
                                 b.new_moment_y[q]*b.new_moment_y[q] +
                                 b.new_moment_z[q]*b.new_moment_z[q]);
    if (q % 2 == 0) {
      const double fn_eff = std::max(b.fn_elastic[q] + b.tensile_capacity[q], 0.);
      const double w = law.rolling_width_ratio*2.*(2.*b.radi[q])*(2.*b.radj[q]) /
                       (2.*b.radi[q] + 2.*b.radj[q]);
      EXPECT_NEAR(mag, 0.5*w*fn_eff, 1e-12*mag);
    }
  }
}

TEST(BondBlock, ABondOutsideTheEnvelopeSendsTheBlockToTheScalarKernels)
{
  if (!lanes_available()) GTEST_SKIP() << "this CPU has no AVX-512 (x86-64-v4)";
  const BlockLaw law = paper_law();
  for (int q : { 0, 5, 15 }) {
    BondBlock<N> tension = random_block(3, 1e-9);
    tension.ref_overlap[q] = 1e-4;  // kn*(overlap - ref) far below -t_mu
    EXPECT_FALSE(step_in_lanes(law, tension)) << "bond " << q;
    BondBlock<N> shear = random_block(3, 1e-9);
    shear.shear_x[q] = 1e-3;  // kt*|spring| = 2500 N, past c_mu + mu*(Fn + t_mu)
    EXPECT_FALSE(step_in_lanes(law, shear)) << "bond " << q;
  }
  BondBlock<N> inside = random_block(3, 1e-9);
  EXPECT_TRUE(step_in_lanes(law, inside));
}
