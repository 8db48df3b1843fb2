// Unit tests of the rolling resistance kernel (rolling_resistance_kernel.h).
#include <gtest/gtest.h>

#include <cmath>

#include "rolling_resistance_kernel.h"

using namespace SlakingRolling;

TEST(RollingResistance, WidthFromHarmonicMeanDiameter)
{
  EXPECT_DOUBLE_EQ(mean_diameter(1e-3, 1e-3, false), 1e-3);
  EXPECT_DOUBLE_EQ(mean_diameter(1e-3, 3e-3, false), 1.5e-3);
  EXPECT_DOUBLE_EQ(mean_diameter(1e-3, 0., true), 1e-3);
  EXPECT_DOUBLE_EQ(virtual_width(0.1, 2e-3), 2e-4);
}

TEST(RollingResistance, DefaultStiffnessIsBedOfNormalSprings)
{
  const double kn = 1e8, w = 1e-4;
  EXPECT_DOUBLE_EQ(default_rolling_stiffness(kn, w, 2), kn*w*w/12.);
  EXPECT_DOUBLE_EQ(default_rolling_stiffness(kn, w, 3), kn*w*w/16.);
  // 2D strip: integral of (kn/w) x^2 dx over [-w/2, w/2]
  const int n = 100000;
  double sum = 0.;
  for (int i = 0; i < n; i++) {
    const double x = -w/2 + (i + 0.5)*w/n;
    sum += kn/w*x*x*w/n;
  }
  EXPECT_NEAR(sum, default_rolling_stiffness(kn, w, 2), 1e-9*sum);
}

TEST(RollingResistance, EffectiveNormalForce)
{
  EXPECT_DOUBLE_EQ(effective_normal_force(-5., false, 100.), 0.);
  EXPECT_DOUBLE_EQ(effective_normal_force(5., false, 100.), 5.);
  EXPECT_DOUBLE_EQ(effective_normal_force(-5., true, 100.), 95.);
  EXPECT_DOUBLE_EQ(effective_normal_force(-150., true, 100.), 0.);
  EXPECT_DOUBLE_EQ(moment_limit(2e-4, 10.), 1e-3);
}

TEST(RollingResistance, ElasticSlopeThenCap)
{
  const double n[3] = {1., 0., 0.};
  const double rate[3] = {0., 0., 2.};  // rad/s about z
  const double dt = 1e-6, k = 3.0, limit = 1e-4;
  double m[3] = {0., 0., 0.};
  int steps_elastic = 0;
  for (int step = 1; step <= 100; step++) {
    RollingStep s = rolling_step(m, n, rate, dt, k, limit, 0.);
    for (int c = 0; c < 3; c++) m[c] = s.moment[c];
    if (!s.capped) {
      EXPECT_NEAR(m[2], k*2.*dt*step, 1e-15);
      steps_elastic = step;
    } else {
      EXPECT_NEAR(m[2], limit, 1e-18);
    }
  }
  // cap reached at k*theta = limit: theta = 1e-4/3 = 2 rad/s * dt * 16.67 steps
  EXPECT_EQ(steps_elastic, 16);
}

TEST(RollingResistance, CapNeverFlipsOrGrows)
{
  const double n[3] = {0., 1., 0.};
  const double m_old[3] = {0., 0., 5e-4};
  const double still[3] = {0., 0., 0.};
  // the cap shrinks (less normal force): the moment shrinks, same sign
  RollingStep s = rolling_step(m_old, n, still, 1e-6, 1., 2e-4, 0.);
  EXPECT_TRUE(s.capped);
  EXPECT_NEAR(s.moment[2], 2e-4, 1e-18);
  // no capacity: zero, never negative
  s = rolling_step(m_old, n, still, 1e-6, 1., 0., 0.);
  EXPECT_EQ(s.moment[2], 0.);
  // unloading reverses the spring elastically, never beyond the cap
  const double back[3] = {0., 0., -1e3};
  s = rolling_step(m_old, n, back, 1e-6, 1., 6e-4, 0.);
  EXPECT_NEAR(s.moment[2], 5e-4 - 1e-3, 1e-15);
  EXPECT_LE(std::fabs(s.moment[2]), 6e-4);
}

TEST(RollingResistance, TorsionIsNotResisted)
{
  const double n[3] = {0., 0., 1.};
  const double m0[3] = {0., 0., 0.};
  const double twist[3] = {0., 0., 7.};
  RollingStep s = rolling_step(m0, n, twist, 1e-3, 10., 1., 0.);
  EXPECT_EQ(s.moment[0], 0.);
  EXPECT_EQ(s.moment[1], 0.);
  EXPECT_EQ(s.moment[2], 0.);
}

TEST(RollingResistance, OldMomentCarriedIntoTangentPlaneNeverGrows)
{
  const double n[3] = {std::sqrt(0.5), std::sqrt(0.5), 0.};
  const double m_old[3] = {1e-4, 0., 0.};
  const double still[3] = {0., 0., 0.};
  RollingStep s = rolling_step(m_old, n, still, 1e-6, 1., 1., 0.);
  const double mag = std::sqrt(s.moment[0]*s.moment[0] + s.moment[1]*s.moment[1] + s.moment[2]*s.moment[2]);
  EXPECT_LE(mag, 1e-4);
  EXPECT_NEAR(s.moment[0]*n[0] + s.moment[1]*n[1], 0., 1e-20);
}

TEST(RollingResistance, DampingOnlyBelowCap)
{
  const double n[3] = {1., 0., 0.};
  const double m0[3] = {0., 0., 0.};
  const double rate[3] = {0., 0., 1.};
  RollingStep s = rolling_step(m0, n, rate, 1e-6, 1., 1., 0.5);
  EXPECT_NEAR(s.total[2], 1e-6 + 0.5, 1e-15);
  EXPECT_NEAR(s.moment[2], 1e-6, 1e-18);
  // damping is clipped to the cap too
  s = rolling_step(m0, n, rate, 1e-6, 1., 0.1, 0.5);
  EXPECT_NEAR(s.total[2], 0.1, 1e-15);
}

// The planar step is the 3D step on a normal in the xy plane with spin about z
// only, bit for bit: elastic, capped, damped and damping-clipped, both signs.
TEST(RollingResistance, PlanarStepIsTheThreeDimensionalStepBitForBit)
{
  const double angles[3] = {0.3, 2.1, -1.2};
  const double moments[4] = {0., 3e-5, -7e-5, 2e-4};
  const double rates[4] = {0., 12.5, -40., 900.};
  const double limits[3] = {0., 5e-5, 1e-3};
  const double dampings[2] = {0., 2e-7};
  int capped = 0, uncapped = 0;
  for (double a : angles)
    for (double m : moments)
      for (double w : rates)
        for (double limit : limits)
          for (double c : dampings) {
            const double n[3] = {std::cos(a), std::sin(a), 0.};
            const double m3[3] = {0., 0., m};
            const double w3[3] = {0., 0., w};
            const RollingStep s = rolling_step(m3, n, w3, 2e-7, 0.8, limit, c);
            const PlanarRollingStep p = rolling_step_planar(m, w, 2e-7, 0.8, limit, c);
            EXPECT_EQ(p.moment, s.moment[2]);
            EXPECT_EQ(p.total, s.total[2]);
            EXPECT_EQ(p.capped, s.capped);
            EXPECT_EQ(s.moment[0], 0.);
            EXPECT_EQ(s.moment[1], 0.);
            (s.capped ? capped : uncapped)++;
          }
  EXPECT_GT(capped, 10);
  EXPECT_GT(uncapped, 10);
}
