// Unit tests of the reach bound (bond_reach_kernel.h): when it holds, pair_loop
// bonded skips cohesion bond/linear's two reach checks, so it must never hold
// where one of them could fail.
#include <gtest/gtest.h>

#include <algorithm>

#include "bond_reach_kernel.h"

using namespace SlakingBond;

namespace {

const double RMIN = 1e-3;         // m
const double REACH_FACTOR = 0.05; // cdf 1.05: covered_min = 1e-4 m
const double DT = 1e-7;           // s

// the checks as cohesion bond/linear makes them (within_reach's first case and
// within_reach_next_step), for one bond
bool checks_pass(double reach, double gap, double vn, double radsum)
{
  const double covered = REACH_FACTOR*radsum;
  return reach < covered && gap + 2.*std::max(vn, 0.)*DT < covered;
}

}  // namespace

TEST(ReachBound, NoBoundWithoutAScannedReach)
{
  EXPECT_FALSE(reach_checks_proven(-1., 0., DT, REACH_FACTOR, RMIN));
}

TEST(ReachBound, AtRestTheReachMustStayBelowTheSmallestCoveredDistance)
{
  EXPECT_TRUE(reach_checks_proven(0.99e-4, 0., DT, REACH_FACTOR, RMIN));
  EXPECT_FALSE(reach_checks_proven(1.0e-4, 0., DT, REACH_FACTOR, RMIN));
  // the margin: a part in 1e9 below the covered distance is not enough
  EXPECT_FALSE(reach_checks_proven(1e-4*(1. - 0.5e-9), 0., DT, REACH_FACTOR, RMIN));
}

TEST(ReachBound, FourStepsOfTheFastestSpeedFillTheRest)
{
  // max_reach 5e-5 m leaves 5e-5 m: 4*v*dt < 5e-5 m for v < 125 m/s
  EXPECT_TRUE(reach_checks_proven(5e-5, 124., DT, REACH_FACTOR, RMIN));
  EXPECT_FALSE(reach_checks_proven(5e-5, 126., DT, REACH_FACTOR, RMIN));
  // the smallest radius sets the covered distance: half of it halves the room
  EXPECT_FALSE(reach_checks_proven(5e-5, 0., DT, REACH_FACTOR, 0.5*RMIN));
}

TEST(ReachBound, WhereItHoldsEveryBondPassesBothChecks)
{
  // bonds within the bound's premises: gap <= reach <= max_reach, vn up to
  // both atoms' speeds, radius sums from 2*rmin up
  int proven = 0;
  for (double max_reach = 0.; max_reach <= 1.2e-4; max_reach += 0.4e-5)
    for (double vmax = 0.; vmax <= 300.; vmax += 10.) {
      if (!reach_checks_proven(max_reach, vmax, DT, REACH_FACTOR, RMIN)) continue;
      proven++;
      for (double radsum = 2.*RMIN; radsum <= 3.*RMIN; radsum += 0.25*RMIN)
        for (double reach = 0.; reach <= max_reach; reach += 0.25*max_reach + 1e-12)
          for (double gap = -1e-5; gap <= reach; gap += 0.25*(reach + 1e-5))
            for (double vn = -2.*vmax; vn <= 2.*vmax; vn += 0.5*vmax + 1e-9)
              EXPECT_TRUE(checks_pass(reach, gap, vn, radsum))
                  << "max_reach " << max_reach << " vmax " << vmax << " radsum " << radsum
                  << " reach " << reach << " gap " << gap << " vn " << vn;
    }
  EXPECT_GT(proven, 100);  // the grid tests the bound where it holds, not nowhere
}
