/* ----------------------------------------------------------------------
    Slaking add-on for LIGGGHTS 3.8.0: wet-dry swelling/shrinking schedule.

    This file is part of an extension of LIGGGHTS, which is open-source,
    distributed under the terms of the GNU Public License, version 2 or
    later. It is distributed in the hope that it will be useful, but
    WITHOUT ANY WARRANTY; without even the implied warranty of
    MERCHANTABILITY or FITNESS FOR A PARTICULAR PURPOSE.

    Pure header-only kernel (no LIGGGHTS includes): the diameter schedule
    of fix swell/shrink, unit-tested in tests/unit/test_swell_schedule.cpp.
------------------------------------------------------------------------- */

#ifndef SWELL_SCHEDULE_KERNEL_H
#define SWELL_SCHEDULE_KERNEL_H

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>
#include "slaking_layout.h"

namespace SwellShrink {

/* The paper's linear schedule (Eq. 1-2) and its extensions.
   Sign convention of the paper: swelling strain is negative, so
   alpha_sw < 0 and alpha_sh > 0, and D/D_ini = 1 - accumulated strain. */
struct SwellScheduleParams {
  double alpha_sw;      // swelling coefficient (< 0): growth is -alpha_sw*D_ini
  double T_sw;          // duration of each swelling phase (> 0)
  double alpha_sh;      // shrinking coefficient (> 0): shrink is alpha_sh*D_ini
  double T_sh;          // duration of each shrinking phase (> 0)
  int cycles;           // number of wet-dry cycles (>= 1)
  double start_time;    // schedule time at which the first swelling starts
  double dwell_wet;     // pause after each swelling phase
  double dwell_dry;     // pause after each shrinking phase
  double ramp_time;     // rate ramp at each phase end; 0 = the paper's abrupt rates

  SwellScheduleParams() :
    alpha_sw(0.), T_sw(0.), alpha_sh(0.), T_sh(0.), cycles(1),
    start_time(0.), dwell_wet(0.), dwell_dry(0.), ramp_time(0.) {}
};

/* One piece of a cycle: the strain changes by strain_change over duration.
   A ramped piece has a trapezoidal rate: it rises linearly from 0 over
   ramp_time, stays constant, and falls linearly to 0 over the last
   ramp_time, so the strain at the piece's end is exactly strain_change. */
struct ScheduleSegment {
  double duration;
  double strain_change;
  int phase;
  double ramp_time;
};

class SwellSchedule {
 public:
  SwellSchedule() : start_(0.), cycles_(1), period_(0.), cycle_strain_(0.) {}

  /* The paper's schedule; validate_params() must have returned "". */
  static SwellSchedule linear(const SwellScheduleParams &p)
  {
    std::vector<ScheduleSegment> segs;
    segs.push_back(make_segment(p.T_sw, p.alpha_sw, SWELLING, p.ramp_time));
    if (p.dwell_wet > 0.) segs.push_back(make_segment(p.dwell_wet, 0., DWELL_WET, 0.));
    segs.push_back(make_segment(p.T_sh, p.alpha_sh, SHRINKING, p.ramp_time));
    if (p.dwell_dry > 0.) segs.push_back(make_segment(p.dwell_dry, 0., DWELL_DRY, 0.));
    return SwellSchedule(segs, p.cycles, p.start_time);
  }

  /* A piecewise-linear strain table for one cycle (paper's sign: swelling
     negative); validate_table() must have returned "". A rising diameter is
     swelling, a falling one shrinking, a flat piece a dwell named after the
     last non-flat piece before it (a cycle that starts flat starts dry). */
  static SwellSchedule table(const std::vector<double> &time,
                             const std::vector<double> &strain,
                             int cycles, double start_time)
  {
    std::vector<ScheduleSegment> segs;
    int last_active = SHRINKING;
    for (size_t i = 0; i + 1 < time.size(); i++) {
      const double d_strain = strain[i+1] - strain[i];
      int phase;
      if (d_strain < 0.) phase = last_active = SWELLING;
      else if (d_strain > 0.) phase = last_active = SHRINKING;
      else phase = (last_active == SWELLING) ? DWELL_WET : DWELL_DRY;
      segs.push_back(make_segment(time[i+1] - time[i], d_strain, phase, 0.));
    }
    return SwellSchedule(segs, cycles, start_time);
  }

  /* D(t)/D_ini at schedule time t. */
  double relative_diameter(double t) const
  { return 1. - strain(t); }

  /* Accumulated strain at schedule time t (paper's sign convention). */
  double strain(double t) const
  {
    int icycle, seg;
    double local;
    const Where where = locate(t, icycle, seg, local);
    if (where == BEFORE) return 0.;
    if (where == AFTER) return cycles_ * cycle_strain_;
    return icycle * cycle_strain_ + seg_strain_begin_[seg]
           + segment_strain(segments_[seg], local);
  }

  int phase(double t) const
  {
    int icycle, seg;
    double local;
    const Where where = locate(t, icycle, seg, local);
    if (where == BEFORE) return NOT_STARTED;
    if (where == AFTER) return FINISHED;
    return segments_[seg].phase;
  }

  /* 1-based cycle number; 0 before the start, the last cycle once finished. */
  int cycle(double t) const
  {
    int icycle, seg;
    double local;
    const Where where = locate(t, icycle, seg, local);
    if (where == BEFORE) return 0;
    if (where == AFTER) return cycles_;
    return icycle + 1;
  }

  /* Time until the phase code changes; 0 once finished. Consecutive pieces
     with the same phase (e.g. in a table) count as one phase. */
  double time_to_next_phase_change(double t) const
  {
    int icycle, seg;
    double local;
    const Where where = locate(t, icycle, seg, local);
    if (where == BEFORE) return start_ - t;
    if (where == AFTER) return 0.;
    const int current = segments_[seg].phase;
    const int nseg = static_cast<int>(segments_.size());
    double remaining = segments_[seg].duration - local;
    int c = icycle, s = seg;
    while (true) {
      if (++s == nseg) { s = 0; if (++c == cycles_) return remaining; }
      if (segments_[s].phase != current) return remaining;
      remaining += segments_[s].duration;
    }
  }

  double start_time() const { return start_; }
  double end_time() const { return start_ + cycles_ * period_; }
  int cycles() const { return cycles_; }

  /* Extremes of D/D_ini over the whole schedule (phase ends are the extremes,
     because the strain is monotonic within each piece). */
  double max_relative_diameter() const { return extreme_relative_diameter(true); }
  double min_relative_diameter() const { return extreme_relative_diameter(false); }

  /* The largest D/D_ini from time t on (the neighbour cutoff must cover it). */
  double max_relative_diameter_after(double t) const
  {
    double best = relative_diameter(t);
    for (int c = 0; c < cycles_; c++)
      for (size_t s = 0; s < segments_.size(); s++) {
        const double end = start_ + c * period_ + seg_begin_[s] + segments_[s].duration;
        if (end <= t) continue;
        best = std::max(best, 1. - (c * cycle_strain_ + seg_strain_begin_[s]
                                    + segments_[s].strain_change));
      }
    return best;
  }

 private:
  SwellSchedule(const std::vector<ScheduleSegment> &segs, int cycles, double start) :
    segments_(segs), start_(start), cycles_(cycles), period_(0.), cycle_strain_(0.)
  {
    for (size_t i = 0; i < segments_.size(); i++) {
      seg_begin_.push_back(period_);
      seg_strain_begin_.push_back(cycle_strain_);
      period_ += segments_[i].duration;
      cycle_strain_ += segments_[i].strain_change;
    }
  }

  static ScheduleSegment make_segment(double duration, double strain_change,
                                      int phase, double ramp_time)
  {
    ScheduleSegment s;
    s.duration = duration;
    s.strain_change = strain_change;
    s.phase = phase;
    s.ramp_time = ramp_time;
    return s;
  }

  /* Strain accumulated after `local` time into the piece. */
  static double segment_strain(const ScheduleSegment &s, double local)
  {
    if (s.strain_change == 0.) return 0.;
    const double tr = s.ramp_time;
    if (tr <= 0.) return s.strain_change * (local / s.duration);
    const double peak_rate = s.strain_change / (s.duration - tr);
    if (local < tr) return 0.5 * peak_rate * local * local / tr;
    const double left = s.duration - local;
    if (left < tr) return s.strain_change - 0.5 * peak_rate * left * left / tr;
    return peak_rate * (local - 0.5 * tr);
  }

  enum Where { BEFORE, INSIDE, AFTER };

  /* Where t lies; INSIDE also gives the 0-based cycle, the piece and the
     time into the piece. */
  Where locate(double t, int &icycle, int &seg, double &local) const
  {
    if (t < start_) return BEFORE;
    const double tau = t - start_;
    if (tau >= cycles_ * period_) return AFTER;
    icycle = std::min(static_cast<int>(std::floor(tau / period_)), cycles_ - 1);
    double in_cycle = tau - icycle * period_;
    if (in_cycle < 0.) {
      // floor() rounding just below a cycle boundary
      icycle--;
      in_cycle = tau - icycle * period_;
    }
    seg = static_cast<int>(std::upper_bound(seg_begin_.begin(), seg_begin_.end(), in_cycle)
                           - seg_begin_.begin()) - 1;
    if (seg < 0) seg = 0;
    local = in_cycle - seg_begin_[seg];
    if (local > segments_[seg].duration) local = segments_[seg].duration;
    return INSIDE;
  }

  double extreme_relative_diameter(bool want_max) const
  {
    double best = 1.;
    for (int c = 0; c < cycles_; c++)
      for (size_t s = 0; s < segments_.size(); s++) {
        const double f = 1. - (c * cycle_strain_ + seg_strain_begin_[s]
                               + segments_[s].strain_change);
        best = want_max ? std::max(best, f) : std::min(best, f);
      }
    return best;
  }

  std::vector<ScheduleSegment> segments_;
  std::vector<double> seg_begin_;         // start of each piece within a cycle
  std::vector<double> seg_strain_begin_;  // strain at the start of each piece
  double start_;
  int cycles_;
  double period_;                         // duration of one cycle
  double cycle_strain_;                   // net strain of one cycle
};

/* ------------------------------------------------------------------ input checks
   Each returns "" when the input is valid, else a message naming the keyword,
   the value given and the range allowed. */

inline std::string format_value(double v)
{
  char buf[64];
  snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

inline std::string validate_common(int cycles, double start_time)
{
  if (cycles < 1)
    return "cycles = " + format_value(cycles) + ": allowed is an integer >= 1";
  if (!(start_time >= 0.) || !std::isfinite(start_time))
    return "start = " + format_value(start_time) + ": allowed is a finite time >= 0";
  return "";
}

inline std::string validate_params(const SwellScheduleParams &p)
{
  if (!(p.alpha_sw < 0.) || !std::isfinite(p.alpha_sw))
    return "alpha_sw = " + format_value(p.alpha_sw) +
           ": allowed is alpha_sw < 0 (swelling is negative, as in the paper)";
  if (!(p.T_sw > 0.) || !std::isfinite(p.T_sw))
    return "T_sw = " + format_value(p.T_sw) + ": allowed is a finite time > 0";
  if (!(p.alpha_sh > 0.) || !std::isfinite(p.alpha_sh))
    return "alpha_sh = " + format_value(p.alpha_sh) +
           ": allowed is alpha_sh > 0 (shrinking is positive, as in the paper)";
  if (!(p.T_sh > 0.) || !std::isfinite(p.T_sh))
    return "T_sh = " + format_value(p.T_sh) + ": allowed is a finite time > 0";
  const std::string common = validate_common(p.cycles, p.start_time);
  if (!common.empty()) return common;
  if (!(p.dwell_wet >= 0.) || !std::isfinite(p.dwell_wet))
    return "dwell_wet = " + format_value(p.dwell_wet) + ": allowed is a finite time >= 0";
  if (!(p.dwell_dry >= 0.) || !std::isfinite(p.dwell_dry))
    return "dwell_dry = " + format_value(p.dwell_dry) + ": allowed is a finite time >= 0";
  const double max_ramp = 0.5 * std::min(p.T_sw, p.T_sh);
  if (!(p.ramp_time >= 0.) || p.ramp_time > max_ramp)
    return "ramp = " + format_value(p.ramp_time) + ": allowed is 0 <= ramp <= " +
           format_value(max_ramp) + " (half of the shorter of T_sw and T_sh)";
  const double fmin = SwellSchedule::linear(p).min_relative_diameter();
  if (!(fmin > 0.))
    return "alpha_sh = " + format_value(p.alpha_sh) + " with alpha_sw = " +
           format_value(p.alpha_sw) + " and cycles = " + format_value(p.cycles) +
           " shrinks particles to D/D_ini = " + format_value(fmin) +
           ": allowed is a schedule whose D/D_ini stays > 0, i.e. cycles*alpha_sh + "
           "(cycles-1)*alpha_sw < 1";
  return "";
}

/* Where a table row came from: "table line L 'text'" when the file's line
   numbers and texts are given (see parse_strain_table), else "table row i". */
inline std::string table_row_name(size_t i, const std::vector<int> *lines,
                                  const std::vector<std::string> *texts)
{
  if (lines && texts && i < lines->size() && i < texts->size())
    return "table line " + format_value((*lines)[i]) + " '" + (*texts)[i] + "'";
  return "table row " + format_value(i + 1);
}

inline std::string validate_table(const std::vector<double> &time,
                                  const std::vector<double> &strain, int cycles,
                                  const std::vector<int> *lines = 0,
                                  const std::vector<std::string> *texts = 0)
{
  if (time.size() != strain.size())
    return "table has " + format_value(time.size()) + " times but " +
           format_value(strain.size()) + " strains";
  if (time.size() < 2)
    return "table has " + format_value(time.size()) +
           " rows: allowed is at least 2 rows (time strain)";
  if (time[0] != 0.)
    return table_row_name(0, lines, texts) + ": table's first time = " + format_value(time[0]) +
           ": allowed is 0 (the cycle start)";
  if (strain[0] != 0.)
    return table_row_name(0, lines, texts) + ": table's first strain = " +
           format_value(strain[0]) + ": allowed is 0 (D = D_ini at the cycle start)";
  for (size_t i = 0; i < time.size(); i++) {
    if (!std::isfinite(time[i]) || !std::isfinite(strain[i]))
      return table_row_name(i, lines, texts) + " (time " + format_value(time[i]) +
             ", strain " + format_value(strain[i]) + ") is not finite: allowed are finite numbers";
    if (i > 0 && !(time[i] > time[i-1]))
      return table_row_name(i, lines, texts) + " has time " + format_value(time[i]) +
             " after " + format_value(time[i-1]) + ": allowed are strictly increasing times";
  }
  std::vector<double> t(time), e(strain);
  const double fmin = SwellSchedule::table(t, e, cycles < 1 ? 1 : cycles, 0.)
                        .min_relative_diameter();
  if (!(fmin > 0.))
    return "table strains reach D/D_ini = " + format_value(fmin) + " within " +
           format_value(cycles) + " cycles: allowed is a table whose D/D_ini = 1 - strain stays > 0";
  return "";
}

/* Parses a table file's text: one "time strain" pair per line; '#' starts a
   comment; blank lines are skipped. Returns "" or a message naming the line.
   lines and texts, when given, receive each data row's file line and text.
   first_column names the first column in the messages (fix moisture's
   swelling table reads "theta strain" with it). */
inline std::string parse_strain_table(const std::string &text, std::vector<double> &time,
                                      std::vector<double> &strain,
                                      std::vector<int> *lines = 0,
                                      std::vector<std::string> *texts = 0,
                                      const std::string &first_column = "time")
{
  time.clear();
  strain.clear();
  if (lines) lines->clear();
  if (texts) texts->clear();
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    lineno++;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string w1, w2, extra;
    if (!(words >> w1)) continue;
    if (!(words >> w2) || (words >> extra))
      return "table line " + format_value(lineno) + " '" + line +
             "': allowed is exactly two numbers, " + first_column + " and strain";
    char *end1 = 0, *end2 = 0;
    const double t = strtod(w1.c_str(), &end1);
    const double e = strtod(w2.c_str(), &end2);
    if (*end1 != '\0' || *end2 != '\0' || w1.empty() || w2.empty())
      return "table line " + format_value(lineno) + " '" + line +
             "' is not two numbers (" + first_column + " strain)";
    time.push_back(t);
    strain.push_back(e);
    if (lines) lines->push_back(lineno);
    if (texts) texts->push_back(w1 + " " + w2);
  }
  if (time.empty())
    return "table has no data rows: allowed is at least 2 rows (" + first_column + " strain)";
  return "";
}

}  // namespace SwellShrink

#endif
