/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.
------------------------------------------------------------------------- */

#include "fix_escape_stop.h"

#include <cmath>
#include <cstdio>
#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "region.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

/* each keyword once (fix_keywords.h; docs/fix_escape_stop.txt) */
const std::vector<SlakingKeywords::Keyword> &FixEscapeStop::keywords()
{
  using namespace SlakingKeywords;
  static const std::vector<Keyword> table = {
    { "region", TEXT, 0., 0., false, NULL, "the ID of a region", 0., true,
      "the scene: particles outside it are stopped" },
    { "every", INTEGER, 1., 1e9, false, NULL, "an integer >= 1", 100., false,
      "steps between checks (on steps that are multiples of it)" },
  };
  return table;
}

FixEscapeStop::FixEscapeStop(LAMMPS *lmp, int narg, char **arg) :
  Fix(lmp, narg, arg), scene(NULL), held(0.), energy_taken(0.), fastest_taken(0.)
{
  static const std::vector<SlakingKeywords::Conflict> no_conflicts;
  SlakingKeywords::Arguments args(keywords());
  const std::string msg = SlakingKeywords::parse(style, no_conflicts, 3, narg, arg, args);
  if (!msg.empty()) error->all(FLERR, msg.c_str());
  region_id = args.text("region");
  nevery = static_cast<int>(args.number("every"));

  vector_flag = 1;
  size_vector = 3;
  global_freq = nevery;
  extvector = 0;
}

int FixEscapeStop::setmask()
{
  return END_OF_STEP;
}

void FixEscapeStop::init()
{
  const int iregion = domain->find_region(region_id.c_str());
  if (iregion < 0) {
    const std::string msg = "Fix escape/stop: region = " + region_id +
        ": no region has this ID (define it with the region command before the fix)";
    error->all(FLERR, msg.c_str());
  }
  scene = domain->regions[iregion];
  if (!atom->rmass_flag || !atom->radius_flag || !atom->omega_flag)
    error->all(FLERR, "Fix escape/stop: needs per-atom masses, radii and spins "
                      "(atom_style sphere or granular)");
}

// end_of_step: after the step's last integration, so the next step starts at rest
void FixEscapeStop::end_of_step()
{
  double ** const x = atom->x;
  double ** const v = atom->v;
  double ** const omega = atom->omega;
  const double * const rmass = atom->rmass;
  const double * const radius = atom->radius;
  const int * const mask = atom->mask;
  const int nlocal = atom->nlocal;

  scene->prematch();
  // this rank's: particles outside, kinetic energy taken, the largest speed taken
  double outside = 0., energy = 0., fastest_sq = 0.;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || scene->match(x[i][0], x[i][1], x[i][2])) continue;
    outside += 1.;
    const double v_sq = v[i][0]*v[i][0] + v[i][1]*v[i][1] + v[i][2]*v[i][2];
    const double w_sq = omega[i][0]*omega[i][0] + omega[i][1]*omega[i][1] +
                        omega[i][2]*omega[i][2];
    // a solid sphere: m v^2 / 2 + (2/5 m r^2) w^2 / 2
    energy += 0.5*rmass[i]*(v_sq + 0.4*radius[i]*radius[i]*w_sq);
    if (v_sq > fastest_sq) fastest_sq = v_sq;
    for (int d = 0; d < 3; d++) v[i][d] = omega[i][d] = 0.;
  }
  double sums[2] = { outside, energy }, all_sums[2];
  MPI_Allreduce(sums, all_sums, 2, MPI_DOUBLE, MPI_SUM, world);
  double all_fastest_sq = 0.;
  MPI_Allreduce(&fastest_sq, &all_fastest_sq, 1, MPI_DOUBLE, MPI_MAX, world);
  const double arrived = all_sums[0] - held;
  held = all_sums[0];
  energy_taken += all_sums[1];
  const double fastest = std::sqrt(all_fastest_sq);
  if (fastest > fastest_taken) fastest_taken = fastest;

  // said each time more particles are outside: what left the scene is stopped, not lost
  if (arrived > 0. && comm->me == 0) {
    char msg[512];
    snprintf(msg, sizeof(msg),
             "Fix escape/stop %s: step " BIGINT_FORMAT ": %.0f particles outside region %s "
             "stopped, %.0f more than at this run's last check (fastest %.4g m/s; %.4g J of "
             "kinetic energy taken in this run)\n",
             id, update->ntimestep, held, region_id.c_str(), arrived, fastest, energy_taken);
    if (screen) fputs(msg, screen);
    if (logfile) fputs(msg, logfile);
  }
}

// 1: particles outside the region at the last check, 2: kinetic energy taken in this
// run (J), 3: the largest speed taken in this run (m/s)
double FixEscapeStop::compute_vector(int n)
{
  if (n == 0) return held;
  if (n == 1) return energy_taken;
  return fastest_taken;
}
