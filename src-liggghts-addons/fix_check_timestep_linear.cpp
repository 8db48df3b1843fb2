/* ----------------------------------------------------------------------
   Slaking DEM add-ons for LIGGGHTS 3.8. GPL v2 or later, as LIGGGHTS.
------------------------------------------------------------------------- */

#include "fix_check_timestep_linear.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_property_global.h"
#include "group.h"
#include "modify.h"
#include "properties.h"
#include "update.h"
#include "timestep_stability_kernel.h"

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

// A finite number in [lower, upper], or a LIGGGHTS error naming the keyword.
double parse_in_range(Error *error, Fix *fix, const char *keyword, const char *text,
                      double lower, double upper)
{
  char *end = NULL;
  const double value = strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(value) || value < lower || value > upper) {
    char msg[256];
    snprintf(msg, sizeof(msg), "'%s %s': expected a number in [%g, %g]", keyword, text, lower, upper);
    error->fix_error(FLERR, fix, msg);
  }
  return value;
}

}

/* ---------------------------------------------------------------------- */

FixCheckTimestepLinear::FixCheckTimestepLinear(LAMMPS *lmp, int narg, char **arg) :
  Fix(lmp, narg, arg),
  warn_fraction(0.2),
  error_fraction(1.0),
  max_normal_stiffness(0.),
  critical_timestep(0.),
  timestep_fraction(0.),
  min_reduced_mass(0.),
  warned(false)
{
  nevery = 100;
  const double huge = std::numeric_limits<double>::max();
  std::set<std::string> given;
  for (int iarg = 3; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg) {
      char msg[128];
      snprintf(msg, sizeof(msg), "keyword '%s' needs a value", arg[iarg]);
      error->fix_error(FLERR, this, msg);
    }
    if (!given.insert(arg[iarg]).second) {
      char msg[128];
      snprintf(msg, sizeof(msg), "keyword '%s' is given twice: give it once", arg[iarg]);
      error->fix_error(FLERR, this, msg);
    }
    if (strcmp(arg[iarg], "every") == 0) {
      const double every = parse_in_range(error, this, "every", arg[iarg+1], 1, 1e9);
      if (every != std::floor(every)) {
        char msg[128];
        snprintf(msg, sizeof(msg), "'every %s': expected an integer >= 1", arg[iarg+1]);
        error->fix_error(FLERR, this, msg);
      }
      nevery = static_cast<int>(every);
    }
    else if (strcmp(arg[iarg], "warn_fraction") == 0)
      warn_fraction = parse_in_range(error, this, "warn_fraction", arg[iarg+1], 1e-12, huge);
    else if (strcmp(arg[iarg], "error_fraction") == 0)
      error_fraction = parse_in_range(error, this, "error_fraction", arg[iarg+1], 1e-12, huge);
    else {
      char msg[256];
      snprintf(msg, sizeof(msg), "unknown keyword '%s' (allowed: every, warn_fraction, error_fraction)", arg[iarg]);
      error->fix_error(FLERR, this, msg);
    }
  }
  if (warn_fraction > error_fraction) {
    char msg[256];
    snprintf(msg, sizeof(msg), "warn_fraction %g must not exceed error_fraction %g", warn_fraction, error_fraction);
    error->fix_error(FLERR, this, msg);
  }

  vector_flag = 1;
  size_vector = 3;
  global_freq = nevery;
  extvector = 0;
}

/* ---------------------------------------------------------------------- */

int FixCheckTimestepLinear::setmask()
{
  return END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixCheckTimestepLinear::init()
{
  if (!atom->rmass_flag)
    error->fix_error(FLERR, this, "needs per-atom masses (atom_style sphere or granular)");

  const int max_type = atom->get_properties()->max_type();
  FixPropertyGlobal *kn = static_cast<FixPropertyGlobal*>(modify->find_fix_property(
      "kn", "property/global", "peratomtypepair", max_type, max_type, style, false));
  if (!kn)
    error->fix_error(FLERR, this, "needs 'fix property/global kn peratomtypepair ...' "
                     "(linear springs, as for hooke/stiffness); for Hertz models use check/timestep/gran");
  max_normal_stiffness = 0.;
  for (int i = 0; i < max_type; i++)
    for (int j = 0; j < max_type; j++)
      max_normal_stiffness = std::max(max_normal_stiffness, kn->compute_array(i, j));
  if (!(max_normal_stiffness > 0.))
    error->fix_error(FLERR, this, "the largest kn is not positive");
}

/* ---------------------------------------------------------------------- */

void FixCheckTimestepLinear::setup(int)
{
  warned = false;
  check();
  // an empty group checks nothing: say so rather than report 0 0 0
  if (group->count(igroup) == 0) {
    char msg[256];
    snprintf(msg, sizeof(msg), "group '%s' has no particles at the start of the run: "
             "nothing to check", group->names[igroup]);
    error->fix_error(FLERR, this, msg);
  }
}

/* ---------------------------------------------------------------------- */

void FixCheckTimestepLinear::end_of_step()
{
  check();
}

/* ----------------------------------------------------------------------
   The pair with the two smallest masses anywhere bounds the fastest contact.
------------------------------------------------------------------------- */

double FixCheckTimestepLinear::smallest_reduced_mass()
{
  const double inf = std::numeric_limits<double>::max();
  double two_smallest[2] = {inf, inf};
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double m = atom->rmass[i];
    if (m < two_smallest[0]) { two_smallest[1] = two_smallest[0]; two_smallest[0] = m; }
    else if (m < two_smallest[1]) two_smallest[1] = m;
  }
  // Gather every rank's two candidates, then pick the global two smallest.
  std::vector<double> all(2 * comm->nprocs);
  MPI_Allgather(two_smallest, 2, MPI_DOUBLE, &all[0], 2, MPI_DOUBLE, world);
  double m1 = inf, m2 = inf;
  for (size_t k = 0; k < all.size(); k++) {
    if (all[k] < m1) { m2 = m1; m1 = all[k]; }
    else if (all[k] < m2) m2 = all[k];
  }
  if (m1 == inf) return 0.;
  // A lone particle only meets walls, which act with its full mass.
  return m2 == inf ? m1 : SlakingDEM::reduced_mass(m1, m2);
}

/* ---------------------------------------------------------------------- */

void FixCheckTimestepLinear::check()
{
  min_reduced_mass = smallest_reduced_mass();
  if (min_reduced_mass <= 0.) return;
  critical_timestep = SlakingDEM::critical_timestep_linear(min_reduced_mass, max_normal_stiffness);
  timestep_fraction = update->dt / critical_timestep;

  char msg[512];
  if (timestep_fraction > error_fraction) {
    snprintf(msg, sizeof(msg),
             "time step %g is %.4g x the critical step %g = 2*sqrt(m_eff/kn) "
             "(m_eff %g, kn %g) at step " BIGINT_FORMAT ", above error_fraction %g: "
             "the integration is unstable. Reduce 'timestep' below %g",
             update->dt, timestep_fraction, critical_timestep, min_reduced_mass,
             max_normal_stiffness, update->ntimestep, error_fraction,
             warn_fraction * critical_timestep);
    error->fix_error(FLERR, this, msg);
  }
  if (timestep_fraction > warn_fraction && !warned) {
    snprintf(msg, sizeof(msg),
             "Fix check/timestep/linear: time step %g is %.4g x the critical step %g "
             "(above warn_fraction %g) at step " BIGINT_FORMAT,
             update->dt, timestep_fraction, critical_timestep, warn_fraction, update->ntimestep);
    error->warning(FLERR, msg);
    warned = true;
  }
}

/* ---------------------------------------------------------------------- */

double FixCheckTimestepLinear::compute_vector(int n)
{
  if (n == 0) return timestep_fraction;
  if (n == 1) return critical_timestep;
  return min_reduced_mass;
}
