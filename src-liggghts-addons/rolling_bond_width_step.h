/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    The rolling resistance of rolling_friction bond/width as one object:
    its per-type-pair parameters, read from the property registry, and its
    step on a contact (rolling_resistance_kernel.h does the physics). Two
    models own one each and share this code: the rolling model, for
    unbonded contacts and walls, and cohesion bond/linear, which rolls its
    intact bonds inside its own step, where the pair's data are at hand
    (a second pass over them in the rolling model cost 2.6 % of the
    instructions of a bonded 3D step).
------------------------------------------------------------------------- */

#ifndef ROLLING_BOND_WIDTH_STEP_H_
#define ROLLING_BOND_WIDTH_STEP_H_

#include "contact_models.h"
#include <cstdio>
#include <vector>
#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "global_properties.h"
#include "modify.h"
#include "pointers.h"
#include "update.h"
#include "rolling_resistance_kernel.h"
#include "type_pair_tables.h"

namespace MODEL_PARAMS
{
  inline static MatrixProperty* createRollingWidthRatio(PropertyRegistry & registry, const char * caller, bool)
  { return createPerTypePairProperty(registry, "rollingWidthRatio", caller); }

  inline static MatrixProperty* createRollingStiffnessOverride(PropertyRegistry & registry, const char * caller, bool)
  { return createPerTypePairProperty(registry, "rollingStiffnessOverride", caller); }

  inline static MatrixProperty* createRollingDamping(PropertyRegistry & registry, const char * caller, bool)
  { return createPerTypePairProperty(registry, "rollingViscousDamping", caller); }
}

namespace LIGGGHTS {
namespace ContactModels {

  class BondWidthRolling : protected Pointers {
  public:
    BondWidthRolling(LAMMPS * lmp) :
      Pointers(lmp), moment_offset(-1), planar(false),
      width_ratio(NULL), k_n(NULL), stiffness_override(NULL), damping(NULL), ntypes_1(0)
    {}

    // the first of the rolling model's three moment slots; -1: no rolling
    void set_moment_offset(int offset) { moment_offset = offset; }
    bool active() const { return moment_offset >= 0; }

    // Reads the parameters at each run's init; errors name the style.
    void connect(PropertyRegistry & registry)
    {
      registry.registerProperty("rollingWidthRatio", &MODEL_PARAMS::createRollingWidthRatio);
      registry.registerProperty("k_n", &MODEL_PARAMS::createKn);
      registry.connect("rollingWidthRatio", width_ratio, "rolling_friction bond/width");
      registry.connect("k_n", k_n, "rolling_friction bond/width");
      const int ntypes = SlakingTables::covered_types(registry, "rollingWidthRatio",
                                                      "rolling_friction bond/width");
      check_matrix("rollingWidthRatio", width_ratio, ntypes, false, "");

      connect_optional(registry, "rollingStiffnessOverride", &MODEL_PARAMS::createRollingStiffnessOverride,
                       stiffness_override, true, " N*m/rad", ntypes);
      connect_optional(registry, "rollingViscousDamping", &MODEL_PARAMS::createRollingDamping,
                       damping, false, " N*m*s/rad", ntypes);

      ntypes_1 = ntypes + 1;
      type_pairs.assign(ntypes_1*ntypes_1, TypePair());
      for (int a = 1; a <= ntypes; a++)
        for (int b = 1; b <= ntypes; b++) {
          TypePair &t = type_pairs[a*ntypes_1 + b];
          t.width_ratio = width_ratio[a][b];
          t.kn = k_n[a][b]/force->nktv2p;
          t.stiffness_override = stiffness_override ? stiffness_override[a][b] : 0.;
          t.damping = damping ? damping[a][b] : 0.;
        }
      planar = domain->dimension == 2;
    }

    // One step on a contact. WALL: a wall contact (Dbar = Di, the wall's
    // area ratio, no partner), a template argument so that the pair loop's
    // code has no wall tests; wj is NULL then. en: the unit normal; fn_eff
    // >= 0 (effective_normal_force).
    template<bool WALL>
    inline __attribute__((always_inline))
    void step(SurfacesCloseData & d, const double *en, double fn_eff, const double *wi,
              const double *wj, ForceData & i_forces, ForceData & j_forces) const
    {
      // no increment in passes that may not change state (setup, compute
      // pair/gran/local): they reproduce the moment of the last step
      const bool update_history = d.computeflag && d.shearupdate;
      step<WALL, 0>(type_pair_index(d.itype, d.jtype), d.radi, d.radj, update_history,
                    update_history ? update->dt : 0., d.contact_history, d.area_ratio, en, fn_eff,
                    wi, wj, i_forces, j_forces);
    }

    // The same step on the pair's values themselves (pair_loop bonded's
    // intact-bond paths keep them in registers, and its pass constants):
    // type_pair from type_pair_index(), dt the increment's time step (0 when
    // update_history is false), history the pair's line. DIM 2: a planar
    // pair of cohesion bond/linear (dimension 2 known); 0: planar decides.
    template<bool WALL, int DIM>
    inline __attribute__((always_inline))
    void step(int type_pair, double radi, double radj, bool update_history, double dt,
              double *history, double area_ratio, const double *en, double fn_eff,
              const double *wi, const double *wj, ForceData & i_forces, ForceData & j_forces) const
    {
      double total[3];
      moment_step<WALL, DIM>(type_pair, radi, radj, update_history, dt, history, en, fn_eff,
                             wi, wj, total);
      const int first = DIM == 2 || planar ? 2 : 0;  // a planar moment: about z alone
      for (int k = first; k < 3; k++) {
        if (WALL) {
          i_forces.delta_torque[k] -= total[k]*area_ratio;
        } else {
          i_forces.delta_torque[k] -= total[k];
          j_forces.delta_torque[k] += total[k];
        }
      }
    }

    // The moment's step itself: total, the moment that j gets (i gets
    // -total); its new spring moment stored in history when update_history.
    // A planar moment has total[0] = total[1] = 0.
    template<bool WALL, int DIM>
    inline __attribute__((always_inline))
    void moment_step(int type_pair, double radi, double radj, bool update_history, double dt,
                     double *history, const double *en, double fn_eff, const double *wi,
                     const double *wj, double *total) const
    {
      const TypePair &t = type_pairs[type_pair];
      const bool planar_moment = DIM == 2 || planar;
      const double dbar = SlakingRolling::mean_diameter(2.*radi, 2.*radj, WALL);
      const double w = SlakingRolling::virtual_width(t.width_ratio, dbar);
      const double k_roll = t.stiffness_override > 0. ? t.stiffness_override
                          : SlakingRolling::default_rolling_stiffness(t.kn, w, planar_moment ? 2 : 3);
      const double limit = SlakingRolling::moment_limit(w, fn_eff);
      double * const moment = &history[moment_offset];

      if (planar_moment) {
        const double rate = WALL ? wi[2] : wi[2] - wj[2];
        const SlakingRolling::PlanarRollingStep s = SlakingRolling::rolling_step_planar(
            moment[2], rate, dt, k_roll, limit, t.damping);
        if (update_history) moment[2] = s.moment;
        total[0] = total[1] = 0.;
        total[2] = s.total;
        return;
      }
      const double rate[3] = { WALL ? wi[0] : wi[0] - wj[0], WALL ? wi[1] : wi[1] - wj[1],
                               WALL ? wi[2] : wi[2] - wj[2] };
      const SlakingRolling::RollingStep s = SlakingRolling::rolling_step(
          moment, en, rate, dt, k_roll, limit, t.damping);
      if (update_history)
        for (int k = 0; k < 3; k++) moment[k] = s.moment[k];
      for (int k = 0; k < 3; k++) total[k] = s.total[k];
    }

    // A type pair's width ratio and kn for pair_loop bonded's vector blocks:
    // false with a stiffness override or damping, which they do not model.
    bool plain_width(int type_pair, double &width_ratio, double &kn) const
    {
      const TypePair &t = type_pairs[type_pair];
      if (t.stiffness_override > 0. || t.damping != 0.) return false;
      width_ratio = t.width_ratio;
      kn = t.kn;
      return true;
    }

    // a type pair's row in the parameter table (the stride the lean path
    // shares with the other models' tables, pair_gran_bonded.h)
    int type_pair_index(int itype, int jtype) const { return itype*ntypes_1 + jtype; }
    int type_pair_stride() const { return ntypes_1; }

  private:
    int moment_offset;
    bool planar;  // dimension 2: the moment has its z component alone
    // the registry's properties (it updates these pointers); read into type_pairs
    double **width_ratio, **k_n, **stiffness_override, **damping;

    // A type pair's rolling parameters, gathered at each run's init.
    struct TypePair {
      double width_ratio;         // b
      double kn;                  // N/m, for the default rolling stiffness
      double stiffness_override;  // N*m/rad; 0: the default kn*w^2/12 (2D) or /16 (3D)
      double damping;             // N*m*s/rad
    };
    std::vector<TypePair> type_pairs;  // (ntypes+1)^2 for the types the tables cover
    int ntypes_1;

    // An optional property: NULL (its default) unless the script defines it.
    // m must be a member: the registry keeps its address.
    void connect_optional(PropertyRegistry & registry, const char *name,
                          MatrixPropertyCreator create,
                          double **&m, bool strictly_positive, const char *unit, int ntypes)
    {
      m = NULL;
      if (!modify->find_fix_property(name, "property/global", "peratomtypepair", ntypes, ntypes,
                                     "rolling_friction bond/width", false))
        return;
      registry.registerProperty(name, create);
      registry.connect(name, m, "rolling_friction bond/width");
      check_matrix(name, m, ntypes, strictly_positive, unit);
    }

    void check_matrix(const char *name, double **m, int ntypes, bool strictly_positive, const char *unit)
    {
      for (int a = 1; a <= ntypes; a++)
        for (int b = 1; b <= ntypes; b++) {
          const double v = m[a][b];
          if (strictly_positive ? v > 0. : v >= 0.) continue;
          char msg[256];
          snprintf(msg, sizeof(msg), "rolling_friction bond/width: %s = %g%s for atom types %d %d, "
                   "but it must be %s 0", name, v, unit, a, b, strictly_positive ? ">" : ">=");
          error->all(FLERR, msg);
        }
    }
  };

}
}

#endif // ROLLING_BOND_WIDTH_STEP_H_
