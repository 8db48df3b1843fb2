// Unit tests of the wet-dry diameter schedule kernel of fix swell/shrink.
// Expected values come from the paper's Eq. 1-2 written out by hand per phase.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "swell_schedule_kernel.h"

using namespace SwellShrink;

namespace {

const double kExact = 1e-12;

SwellScheduleParams paper_2d()
{
  // Section 4 of the paper: alpha_sw=-0.1, T_sw=2 s, alpha_sh=0.1, T_sh=2 s, 2 cycles.
  SwellScheduleParams p;
  p.alpha_sw = -0.1;
  p.T_sw = 2.0;
  p.alpha_sh = 0.1;
  p.T_sh = 2.0;
  p.cycles = 2;
  return p;
}

// Eq. 1-2 with an asymmetric schedule, phase by phase: D/D_ini at time t.
double eq12_relative_diameter(const SwellScheduleParams &p, double t)
{
  double f = 1.0;
  double t1 = p.start_time;
  if (t < t1) return 1.0;
  for (int c = 0; c < p.cycles; c++) {
    const double t2 = t1 + p.T_sw;
    if (t < t2) return f - p.alpha_sw / p.T_sw * (t - t1);
    const double f2 = f - p.alpha_sw;
    const double t3 = t2 + p.dwell_wet;
    if (t < t3) return f2;
    const double t4 = t3 + p.T_sh;
    if (t < t4) return f2 - p.alpha_sh / p.T_sh * (t - t3);
    f = f2 - p.alpha_sh;
    t1 = t4 + p.dwell_dry;
    if (t < t1) return f;
  }
  return f;
}

}  // namespace

TEST(SwellSchedule, PaperScheduleMatchesEq12Exactly)
{
  const SwellScheduleParams p = paper_2d();
  ASSERT_EQ(validate_params(p), "");
  const SwellSchedule s = SwellSchedule::linear(p);
  // Within and at the ends of each of the 4 phases of 2 cycles.
  const double times[] = {0.0, 0.3, 1.0, 1.999, 2.0, 2.5, 3.7, 4.0, 4.4, 5.9, 6.0, 7.25, 7.999};
  for (double t : times)
    EXPECT_NEAR(s.relative_diameter(t), eq12_relative_diameter(p, t), kExact) << "t=" << t;
  EXPECT_NEAR(s.relative_diameter(1.0), 1.05, kExact);
  EXPECT_NEAR(s.relative_diameter(2.0), 1.10, kExact);
  EXPECT_NEAR(s.relative_diameter(3.0), 1.05, kExact);
  EXPECT_NEAR(s.relative_diameter(4.0), 1.00, kExact);
  EXPECT_NEAR(s.relative_diameter(8.0), 1.00, kExact);
  EXPECT_NEAR(s.relative_diameter(100.0), 1.00, kExact);
}

TEST(SwellSchedule, AsymmetricScheduleWithDwellsAndStartMatchesEq12)
{
  SwellScheduleParams p;
  p.alpha_sw = -0.12;
  p.T_sw = 1.5;
  p.alpha_sh = 0.07;
  p.T_sh = 0.8;
  p.cycles = 3;
  p.start_time = 0.25;
  p.dwell_wet = 0.4;
  p.dwell_dry = 0.3;
  ASSERT_EQ(validate_params(p), "");
  const SwellSchedule s = SwellSchedule::linear(p);
  const double period = 1.5 + 0.4 + 0.8 + 0.3;
  EXPECT_NEAR(s.end_time(), 0.25 + 3 * period, kExact);
  for (int k = 0; k <= 1000; k++) {
    const double t = 0.001 * k * (s.end_time() + 0.5);
    EXPECT_NEAR(s.relative_diameter(t), eq12_relative_diameter(p, t), kExact) << "t=" << t;
  }
  // The net growth per cycle accumulates: 0.12 - 0.07 = 0.05 per cycle.
  EXPECT_NEAR(s.relative_diameter(s.end_time()), 1.15, kExact);
  EXPECT_NEAR(s.max_relative_diameter(), 1.0 + 2 * 0.05 + 0.12, kExact);
  EXPECT_NEAR(s.min_relative_diameter(), 1.0, kExact);
}

TEST(SwellSchedule, PhaseCycleAndTimeToNextChange)
{
  SwellScheduleParams p = paper_2d();
  p.start_time = 1.0;
  p.dwell_wet = 0.5;
  p.dwell_dry = 0.25;
  const SwellSchedule s = SwellSchedule::linear(p);
  // Cycle 1: swell [1,3), wet dwell [3,3.5), shrink [3.5,5.5), dry dwell [5.5,5.75);
  // cycle 2 is the same 4.75 later, ending at 10.5.
  struct Case { double t; int phase; int cycle; double next; };
  const Case cases[] = {
    {0.0, NOT_STARTED, 0, 1.0},  {0.4, NOT_STARTED, 0, 0.6},
    {1.0, SWELLING, 1, 2.0},     {2.9, SWELLING, 1, 0.1},
    {3.2, DWELL_WET, 1, 0.3},    {4.0, SHRINKING, 1, 1.5},
    {5.6, DWELL_DRY, 1, 0.15},   {5.75, SWELLING, 2, 2.0},
    {8.0, DWELL_WET, 2, 0.25},   {9.0, SHRINKING, 2, 1.25},
    {10.3, DWELL_DRY, 2, 0.2},   {10.5, FINISHED, 2, 0.0},
    {50.0, FINISHED, 2, 0.0},
  };
  for (const Case &c : cases) {
    EXPECT_EQ(s.phase(c.t), c.phase) << "t=" << c.t;
    EXPECT_EQ(s.cycle(c.t), c.cycle) << "t=" << c.t;
    EXPECT_NEAR(s.time_to_next_phase_change(c.t), c.next, kExact) << "t=" << c.t;
  }
  EXPECT_TRUE(phase_is_idle(s.phase(3.2)));
  EXPECT_FALSE(phase_is_idle(s.phase(4.0)));
}

TEST(SwellSchedule, LargestDiameterStillToCome)
{
  SwellScheduleParams p = paper_2d();
  p.alpha_sh = 0.05;  // net growth of 0.05 per cycle: cycle 2 peaks at 1.15
  const SwellSchedule s = SwellSchedule::linear(p);
  EXPECT_NEAR(s.max_relative_diameter(), 1.15, kExact);
  EXPECT_NEAR(s.max_relative_diameter_after(0.0), 1.15, kExact);
  EXPECT_NEAR(s.max_relative_diameter_after(5.0), 1.15, kExact);
  // In the last shrink the peak is behind: the current value is the largest.
  EXPECT_NEAR(s.max_relative_diameter_after(7.0), s.relative_diameter(7.0), kExact);
  EXPECT_NEAR(s.max_relative_diameter_after(20.0), 1.10, kExact);
}

TEST(SwellSchedule, BackToBackPhasesSkipEmptyDwells)
{
  const SwellSchedule s = SwellSchedule::linear(paper_2d());
  EXPECT_EQ(s.phase(1.999), SWELLING);
  EXPECT_EQ(s.phase(2.0), SHRINKING);
  EXPECT_NEAR(s.time_to_next_phase_change(1.5), 0.5, kExact);
  EXPECT_EQ(s.phase(4.0), SWELLING);
  EXPECT_EQ(s.cycle(4.0), 2);
}

TEST(SwellSchedule, RampKeepsPhaseEndDiametersExact)
{
  SwellScheduleParams p = paper_2d();
  p.ramp_time = 0.5;
  ASSERT_EQ(validate_params(p), "");
  const SwellSchedule ramped = SwellSchedule::linear(p);
  const SwellSchedule abrupt = SwellSchedule::linear(paper_2d());
  const double phase_ends[] = {0.0, 2.0, 4.0, 6.0, 8.0};
  for (double t : phase_ends)
    EXPECT_NEAR(ramped.relative_diameter(t), abrupt.relative_diameter(t), kExact) << "t=" << t;
  EXPECT_NEAR(ramped.relative_diameter(2.0), 1.1, kExact);
  // Symmetric trapezoid: the phase midpoint is also the linear value.
  EXPECT_NEAR(ramped.relative_diameter(1.0), 1.05, kExact);
  // Peak rate 0.1/(2-0.5); inside the first ramp the strain is quadratic.
  const double peak = 0.1 / 1.5;
  EXPECT_NEAR(ramped.relative_diameter(0.25), 1.0 + 0.5 * peak * 0.25 * 0.25 / 0.5, kExact);
  EXPECT_NEAR(ramped.relative_diameter(0.5), 1.0 + 0.5 * peak * 0.5, kExact);
  EXPECT_NEAR(ramped.relative_diameter(1.2), 1.0 + peak * (1.2 - 0.25), kExact);
  EXPECT_NEAR(ramped.relative_diameter(1.75), 1.1 - 0.5 * peak * 0.25 * 0.25 / 0.5, kExact);
}

TEST(SwellSchedule, RampRateIsContinuous)
{
  SwellScheduleParams p = paper_2d();
  p.ramp_time = 0.4;
  const SwellSchedule s = SwellSchedule::linear(p);
  // The finite-difference rate changes by at most (peak/ramp)*h between steps.
  const double h = 1e-4;
  const double peak = 0.1 / (2.0 - 0.4);
  double prev_rate = 0.0;
  for (int k = 1; k < 80000; k++) {
    const double t = k * h;
    const double rate = (s.relative_diameter(t) - s.relative_diameter(t - h)) / h;
    ASSERT_LE(std::fabs(rate - prev_rate), 1.01 * peak / 0.4 * h + 1e-9) << "t=" << t;
    prev_rate = rate;
  }
  // The abrupt schedule jumps by 2*rate at t=2.
  const SwellSchedule abrupt = SwellSchedule::linear(paper_2d());
  const double jump = (abrupt.relative_diameter(2.0 + h) - abrupt.relative_diameter(2.0)) / h
                    - (abrupt.relative_diameter(2.0) - abrupt.relative_diameter(2.0 - h)) / h;
  EXPECT_NEAR(jump, -0.1, 1e-6);
}

TEST(SwellSchedule, RejectsBadParameters)
{
  SwellScheduleParams p = paper_2d();
  p.alpha_sw = 0.0;
  EXPECT_NE(validate_params(p).find("alpha_sw = 0"), std::string::npos);
  p = paper_2d(); p.alpha_sh = -0.1;
  EXPECT_NE(validate_params(p).find("alpha_sh = -0.1"), std::string::npos);
  p = paper_2d(); p.T_sw = 0.0;
  EXPECT_NE(validate_params(p).find("T_sw = 0"), std::string::npos);
  p = paper_2d(); p.T_sh = -1.0;
  EXPECT_NE(validate_params(p).find("T_sh = -1"), std::string::npos);
  p = paper_2d(); p.cycles = 0;
  EXPECT_NE(validate_params(p).find("cycles = 0"), std::string::npos);
  p = paper_2d(); p.ramp_time = 1.5;
  EXPECT_NE(validate_params(p).find("ramp = 1.5"), std::string::npos);
  p = paper_2d(); p.dwell_wet = -0.1;
  EXPECT_NE(validate_params(p).find("dwell_wet"), std::string::npos);
  // A shrink to zero: 1 + 0.1 - 1.1 = 0.
  p = paper_2d(); p.alpha_sh = 1.1; p.cycles = 1;
  EXPECT_NE(validate_params(p).find("D/D_ini"), std::string::npos);
  // Net shrink per cycle accumulates: after 3 cycles of -0.3 + ... reaches <= 0.
  p = paper_2d(); p.alpha_sw = -0.1; p.alpha_sh = 0.45; p.cycles = 3;
  EXPECT_NE(validate_params(p).find("alpha_sh"), std::string::npos);
  p.cycles = 2;
  EXPECT_EQ(validate_params(p), "");
}

TEST(SwellSchedule, TableScheduleInterpolatesAndRepeats)
{
  // A lab-like curve: fast then slow swelling, flat, shrinking (paper's sign).
  const std::vector<double> t = {0.0, 0.5, 1.5, 2.0, 3.0};
  const std::vector<double> e = {0.0, -0.06, -0.08, -0.08, -0.01};
  ASSERT_EQ(validate_table(t, e, 2), "");
  const SwellSchedule s = SwellSchedule::table(t, e, 2, 0.5);
  EXPECT_NEAR(s.relative_diameter(0.5), 1.0, kExact);
  EXPECT_NEAR(s.relative_diameter(0.75), 1.03, kExact);
  EXPECT_NEAR(s.relative_diameter(1.5), 1.07, kExact);
  EXPECT_NEAR(s.relative_diameter(2.2), 1.08, kExact);
  EXPECT_NEAR(s.relative_diameter(3.0), 1.045, kExact);
  // The second cycle starts from the first one's end value.
  EXPECT_NEAR(s.relative_diameter(3.5), 1.01, kExact);
  EXPECT_NEAR(s.relative_diameter(3.75), 1.04, kExact);
  EXPECT_NEAR(s.relative_diameter(10.0), 1.02, kExact);
  EXPECT_EQ(s.phase(1.0), SWELLING);
  // The two swelling rows are one phase for the time to the next change.
  EXPECT_NEAR(s.time_to_next_phase_change(0.6), 1.4, kExact);
  EXPECT_EQ(s.phase(2.2), DWELL_WET);
  EXPECT_EQ(s.phase(3.0), SHRINKING);
  EXPECT_EQ(s.cycle(3.6), 2);
  EXPECT_EQ(s.phase(6.5), FINISHED);
  EXPECT_NEAR(s.max_relative_diameter(), 1.09, kExact);
}

TEST(SwellSchedule, RejectsMalformedTables)
{
  std::vector<double> t, e;
  EXPECT_EQ(parse_strain_table("# t strain\n0 0\n1 -0.1\n\n2 0.0 # end\n", t, e), "");
  EXPECT_EQ(t.size(), 3u);
  EXPECT_NEAR(e[1], -0.1, 0.0);
  EXPECT_NE(parse_strain_table("0 0\n1\n", t, e).find("line 2"), std::string::npos);
  EXPECT_NE(parse_strain_table("0 0\n1 -0.1 7\n", t, e).find("line 2"), std::string::npos);
  EXPECT_NE(parse_strain_table("0 0\n1 abc\n", t, e).find("line 2"), std::string::npos);
  EXPECT_NE(parse_strain_table("# only a comment\n", t, e).find("no data"), std::string::npos);

  EXPECT_NE(validate_table({0.0}, {0.0}, 1).find("at least 2"), std::string::npos);
  EXPECT_NE(validate_table({0.1, 1.0}, {0.0, -0.1}, 1).find("first time"), std::string::npos);
  EXPECT_NE(validate_table({0.0, 1.0}, {0.05, -0.1}, 1).find("first strain"), std::string::npos);
  EXPECT_NE(validate_table({0.0, 2.0, 1.0}, {0.0, -0.1, 0.0}, 1).find("increasing"),
            std::string::npos);
  EXPECT_NE(validate_table({0.0, 1.0, 1.0}, {0.0, -0.1, 0.0}, 1).find("row 3"),
            std::string::npos);
  EXPECT_NE(validate_table({0.0, 1.0}, {0.0, 1.0}, 1).find("D/D_ini"), std::string::npos);
  // A net shrink of 0.4 per cycle reaches 0 in the third cycle.
  EXPECT_EQ(validate_table({0.0, 1.0}, {0.0, 0.4}, 2), "");
  EXPECT_NE(validate_table({0.0, 1.0}, {0.0, 0.4}, 3).find("D/D_ini"), std::string::npos);
}

TEST(SwellSchedule, TableErrorsNameTheFileLineAndQuoteIt)
{
  std::vector<double> t, e;
  std::vector<int> lines;
  std::vector<std::string> texts;
  ASSERT_EQ(parse_strain_table("# t strain\n0 0\n\n1 -0.1 # peak\n0.5 0\n", t, e, &lines, &texts), "");
  EXPECT_EQ(lines, (std::vector<int>{2, 4, 5}));
  EXPECT_EQ(texts[1], "1 -0.1");
  // order and value errors name the file line, not the data row
  EXPECT_NE(validate_table(t, e, 1, &lines, &texts).find("table line 5 '0.5 0'"), std::string::npos);
  ASSERT_EQ(parse_strain_table("0 0\n\n1 nan\n", t, e, &lines, &texts), "");
  const std::string msg = validate_table(t, e, 1, &lines, &texts);
  EXPECT_NE(msg.find("table line 3 '1 nan'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
  // without the line numbers: the data row, and the values
  EXPECT_NE(validate_table(t, e, 1).find("table row 2 (time 1, strain nan)"), std::string::npos);
}
