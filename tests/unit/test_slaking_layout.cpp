// The storage layout header (slaking_layout.h): the values that Python reads from the
// header text and that restart files depend on must not drift.
#include <gtest/gtest.h>

#include "slaking_layout.h"

using namespace SlakingBond;

TEST(SlakingLayout, BondSlotsAreContiguousFromTheState)
{
  EXPECT_EQ(SLOT_STATE, 0);
  EXPECT_EQ(N_BOND_SLOTS, SLOT_TENSILE_CAPACITY + 1);
}

TEST(SlakingLayout, EveryBreakHasExactlyOnePhaseColumn)
{
  // swelling + shrinking + other = tension + shear: three distinct columns
  EXPECT_NE(EVENT_BROKEN_SWELLING, EVENT_BROKEN_SHRINKING);
  EXPECT_NE(EVENT_BROKEN_OTHER, EVENT_BROKEN_SWELLING);
  EXPECT_NE(EVENT_BROKEN_OTHER, EVENT_BROKEN_SHRINKING);
  EXPECT_EQ(N_BOND_EVENTS, EVENT_BROKEN_WET + 1);
}

TEST(SlakingLayout, OnlySwellingAndShrinkingAreActivePhases)
{
  for (int phase = SwellShrink::NOT_STARTED; phase <= SwellShrink::FINISHED; phase++)
    EXPECT_EQ(SwellShrink::phase_is_idle(phase),
              phase != SwellShrink::SWELLING && phase != SwellShrink::SHRINKING);
}
