/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    cohesion bond/linear: the linear contact bond (tensile strength t_mu,
    shear strength c_mu, Mohr-Coulomb envelope) for
      pair_style gran model hooke/stiffness tangential bond/history cohesion bond/linear
    It is the linear contact bond of "Discrete particle simulation model for
    slaking of geomaterials including swelling clay minerals", section 3.1,
    after its refs [7] Utili & Nova 2008 and [8] Fukumoto 2015 (README.md,
    "The paper").

    The physics of one bond step is bond_step_kernel.h (one kernel for
    bonds in contact and at a gap); this class only gathers the pair's
    kinematics from LIGGGHTS and applies the result. The slots it keeps are
    listed in slaking_layout.h. The bond's shear spring is tangential
    bond/history's own spring (stock tangential history cannot carry a
    bond: it caps at mu*|Fn| and forgets its spring at a gap): while a bond
    is intact this model advances it and applies its elastic force and the
    tangential damping -gammat*vt, and tangential bond/history does nothing
    for it. An unbonded or broken contact never reaches this model's force
    code: it is exactly stock tangential history.

    With rolling_friction bond/width, an intact bond's rolling resistance is
    applied here too, right after the bond's forces, by that model's code
    (rolling_bond_width_step.h): the rolling model then skips intact bonds.

    Bonds form only through the form_bonds command (bond_linear_formation.h).
    With fix moisture and wet strengths (bondTensileStrengthWet,
    bondShearStrengthWet) the envelope softens with the pair's water content
    (moisture_kernel.h); without them nothing here reads water.
    Docs: docs/cohesion_bond_linear.txt.
------------------------------------------------------------------------- */

#ifdef COHESION_MODEL
COHESION_MODEL(COHESION_BOND_LINEAR,bond/linear,21)
#else

#ifndef COHESION_MODEL_BOND_LINEAR_H_
#define COHESION_MODEL_BOND_LINEAR_H_

#include "contact_models.h"
#include "cohesion_model_base.h"
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <string>
#include <vector>
#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "fix_property_atom.h"
#include "force.h"
#include "global_properties.h"
#include "modify.h"
#include "neighbor.h"
#include "pair_gran.h"
#include "update.h"
#include "bond_pair_kernel.h"
#include "bond_step_kernel.h"
#include "bond_block_kernel.h"
#include "bond_reach_kernel.h"
#include "bond_linear_formation.h"
#include "moisture_kernel.h"
#include "rolling_bond_width_step.h"
#include "slaking_layout.h"
#include "timestep_stability_kernel.h"
#include "type_pair_tables.h"

namespace MODEL_PARAMS
{
  inline static MatrixProperty* createBondTensileStrength(PropertyRegistry & registry, const char * caller, bool)
  { return createPerTypePairProperty(registry, "bondTensileStrength", caller); }

  inline static MatrixProperty* createBondShearStrength(PropertyRegistry & registry, const char * caller, bool)
  { return createPerTypePairProperty(registry, "bondShearStrength", caller); }

  inline static MatrixProperty* createBondTensileStrengthWet(PropertyRegistry & registry, const char * caller, bool)
  { return createPerTypePairProperty(registry, "bondTensileStrengthWet", caller); }

  inline static MatrixProperty* createBondShearStrengthWet(PropertyRegistry & registry, const char * caller, bool)
  { return createPerTypePairProperty(registry, "bondShearStrengthWet", caller); }
}

namespace LIGGGHTS {
namespace ContactModels {

  // An intact bond as pair_loop bonded hands it over, in contact or at a gap.
  struct IntactPair {
    int i, j;
    int type_pair;            // itype*stride + jtype, the row of every model's table
    double radi, radj, radsum;
    double *history;          // the pair's contact history line
    int *flags;               // its contact flags, or NULL
    bool computeflag, update_history;
    const double *omega_i, *omega_j;
  };

  // In contact: with the surface and normal models' results on it.
  struct IntactContact : IntactPair {
    double en[3], deltan, vn, vt[3];  // vt: at the contact point
    double cri, crj;          // contact point from each centre
    double gamman, gammat;    // the normal model's damping (m* applied)
  };

  template<>
  class CohesionModel<COHESION_BOND_LINEAR> : public CohesionModelBase {

    // smallest reach registered for the contact distance, in units of the
    // smallest radius: room for one step's separation of a bond about to break
    static constexpr double MIN_REACH_MARGIN = 0.05;

  public:
    CohesionModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      CohesionModelBase(lmp, hsetup, c),
      cmb(c), shear_offset(-1), tensile_strength(NULL), shear_strength(NULL), coeff_frict(NULL),
      k_n(NULL), k_t(NULL), gamma_n(NULL), gamma_t(NULL),
      envelope_cutoff(false), envelope_slip(false), gap_tolerance(0.),
      absolute_damping(false), tangential_damping(true), forming(false), radii_can_change(false),
      planar(false),
      reach_factor(0.), intact_dt(0.), step_dt(0.), reach_checked_each_step(true),
      bonds_max_reach(-1.),
      fix_events(NULL), fix_phase(NULL), fix_theta(NULL), fix_water_phase(NULL), softening(false),
      rolling(lmp), ntypes_1(0), fix_broken_pairs(NULL)
    {
      history_offset = hsetup->add_history_value(SlakingNames::HISTORY_BOND_STATE, "0");
      hsetup->add_history_value("bond_ref_overlap", "0");
      hsetup->add_history_value("bond_normal_force", "0");
      hsetup->add_history_value("bond_tensile_capacity", "0");
      c->add_history_offset(SlakingNames::HISTORY_BOND_STATE, history_offset);
    }

    void registerSettings(Settings & settings)
    {
      settings.registerOnOff("envelope_cutoff", envelope_cutoff, false);
      settings.registerOnOff("envelope_slip", envelope_slip, false);
      settings.registerDoubleSetting("bond_gap_tolerance", gap_tolerance, 0.);
      // the normal model's damping switches, to damp bonds at a gap alike
      settings.registerOnOff("absolute_damping", absolute_damping);
      settings.registerOnOff("tangential_damping", tangential_damping, true);
    }

    void postSettings(IContactHistorySetup *, ContactModelBase *)
    {
      if (envelope_cutoff && envelope_slip)
        error->all(FLERR, "cohesion bond/linear: 'envelope_cutoff on' and 'envelope_slip on' "
                   "exclude each other; the default (both off) is the shifted envelope");
      if (!(gap_tolerance >= 0.)) {
        char msg[256];
        snprintf(msg, sizeof(msg), "cohesion bond/linear: bond_gap_tolerance = %g m, but it "
                 "must be >= 0 (0: only overlapping contacts bond)", gap_tolerance);
        error->all(FLERR, msg);
      }
      envelope = envelope_cutoff ? SlakingBond::ENVELOPE_CUTOFF
               : envelope_slip ? SlakingBond::ENVELOPE_SLIP : SlakingBond::ENVELOPE_SHIFTED;
      // rolling_friction bond/width and tangential bond/history register
      // these (they are built after this model; -1 without them)
      rolling.set_moment_offset(cmb->get_history_offset(SlakingNames::HISTORY_ROLLING_MOMENT));
      shear_offset = cmb->get_history_offset(SlakingNames::HISTORY_SHEAR);
    }

    void connectToProperties(PropertyRegistry & registry)
    {
      if (cmb->is_wall()) return;  // walls are never bonded: nothing to read

      PairGran *pg = dynamic_cast<PairGran*>(force->pair);
      if (!pg || !pg->contact_match("normal", "hooke/stiffness") ||
          !pg->contact_match("tangential", "bond/history"))
        error->all(FLERR, "cohesion bond/linear requires 'model hooke/stiffness tangential "
                   "bond/history' (the paper's linear springs; the bond's shear spring is "
                   "tangential bond/history's)");

      registry.registerProperty("bondTensileStrength", &MODEL_PARAMS::createBondTensileStrength);
      registry.registerProperty("bondShearStrength", &MODEL_PARAMS::createBondShearStrength);
      registry.registerProperty("coeffFrict", &MODEL_PARAMS::createCoeffFrict);
      registry.registerProperty("k_n", &MODEL_PARAMS::createKn);
      registry.registerProperty("k_t", &MODEL_PARAMS::createKt);
      registry.connect("bondTensileStrength", tensile_strength, "cohesion bond/linear");
      registry.connect("bondShearStrength", shear_strength, "cohesion bond/linear");
      registry.connect("coeffFrict", coeff_frict, "cohesion bond/linear");
      registry.connect("k_n", k_n, "cohesion bond/linear");
      registry.connect("k_t", k_t, "cohesion bond/linear");
      if (absolute_damping) {
        registry.registerProperty("gamman_abs", &MODEL_PARAMS::createGammanAbs);
        registry.registerProperty("gammat_abs", &MODEL_PARAMS::createGammatAbs);
        registry.connect("gamman_abs", gamma_n, "cohesion bond/linear");
        registry.connect("gammat_abs", gamma_t, "cohesion bond/linear");
      } else {
        registry.registerProperty("gamman", &MODEL_PARAMS::createGamman);
        registry.registerProperty("gammat", &MODEL_PARAMS::createGammat);
        registry.connect("gamman", gamma_n, "cohesion bond/linear");
        registry.connect("gammat", gamma_t, "cohesion bond/linear");
      }

      const int ntypes = SlakingTables::covered_types(registry, "bondTensileStrength",
                                                      "cohesion bond/linear");
      ntypes_1 = ntypes + 1;
      type_pairs.assign(ntypes_1*ntypes_1, TypePair());
      double max_reach = 0.;  // largest gap an intact bond can open before it breaks
      for (int a = 1; a <= ntypes; a++)
        for (int b = 1; b <= ntypes; b++) {
          require_non_negative("bondTensileStrength", tensile_strength[a][b], a, b, "N");
          require_non_negative("bondShearStrength", shear_strength[a][b], a, b, "N");
          if (!(k_n[a][b] > 0.)) {
            char msg[256];
            snprintf(msg, sizeof(msg), "cohesion bond/linear: kn = %g for atom types %d %d, "
                     "but a bond needs kn > 0", k_n[a][b], a, b);
            error->all(FLERR, msg);
          }
          TypePair &t = type_pairs[a*ntypes_1 + b];
          t.bond.envelope.tensile_strength = tensile_strength[a][b];
          t.bond.envelope.shear_strength = shear_strength[a][b];
          t.bond.envelope.friction = coeff_frict[a][b];
          t.bond.envelope.envelope = envelope;
          t.bond.kn = k_n[a][b]/force->nktv2p;
          t.bond.kt = k_t[a][b]/force->nktv2p;
          t.tensile_capacity = SlakingBond::tensile_capacity_at_zero_shear(t.bond.envelope);
          t.tensile_reach = tensile_strength[a][b]/t.bond.kn;
          t.gamma_n = gamma_n[a][b];
          t.gamma_t = tangential_damping ? gamma_t[a][b] : 0.;
          max_reach = std::max(max_reach, gap_tolerance + t.tensile_reach);
        }
      connect_water(registry);
      if (rolling.active()) rolling.connect(registry);

      fix_events = static_cast<FixPropertyAtom*>(modify->find_fix_property(
          SlakingNames::PROPERTY_BOND_EVENTS, "property/atom", "vector",
          SlakingBond::N_BOND_EVENTS, 0,
          "cohesion bond/linear", false));
      if (!fix_events) {
        const char *arg[] = {SlakingNames::PROPERTY_BOND_EVENTS, "all", "property/atom",
                             SlakingNames::PROPERTY_BOND_EVENTS, "vector",
                             "yes", "no", "no", "0.", "0.", "0.", "0.", "0.", "0.", "0.", "0."};
        fix_events = modify->add_fix_property_atom(8 + SlakingBond::N_BOND_EVENTS,
                                                   const_cast<char**>(arg), "cohesion bond/linear");
      }
      connect_broken_type_pairs();
      fix_phase = modify->find_fix_style_strict("swell/shrink", 0);
      fix_water_phase = fix_phase ? NULL : static_cast<FixPropertyAtom*>(modify->find_fix_property(
          SlakingNames::PROPERTY_MOISTURE_PHASE, "property/atom", "scalar",
          0, 0, "cohesion bond/linear", false));
      forming = SlakingBond::formation_requested(modify);
      radii_can_change = false;
      for (int f = 0; f < modify->nfix; f++)
        if (modify->fix[f]->rad_mass_vary_flag) radii_can_change = true;
      // enforce2d on all atoms keeps z of v, and x and y of omega, at zero, and
      // so each particle's z where it is (require_one_plane: all at one z)
      const Fix *flat = modify->find_fix_style("enforce2d", 0);
      planar = domain->dimension == 2 && flat && flat->igroup == 0;

      // With no bond in the system and none to form, nothing acts at a gap:
      // register nothing, and the neighbour lists stay stock's.
      if (!forming && !bonds_exist()) return;
      if (planar) require_one_plane();

      // Persistence at a gap: surfacesClose sees pairs within cdf*(ri+rj); the
      // factor 2 leaves room for particles shrinking during a run. Bonds are
      // checked against it when they form and at each run's setup (check_reach).
      // A reach beyond half the smallest radius (huge t_mu/kn) is not
      // registered: it would blow the neighbour cutoff up to the box size;
      // such bonds check their actual gap instead. A tiny reach (t_mu -> 0)
      // gets a margin: a pair that jumps from overlap past the covered gap in
      // one step is never seen at a gap, so its bond would vanish without
      // being counted as broken (check_step guards it).
      double rmin_local = 1e300, rmin = 1e300;
      for (int i = 0; i < atom->nlocal; i++) rmin_local = std::min(rmin_local, atom->radius[i]);
      MPI_Allreduce(&rmin_local, &rmin, 1, MPI_DOUBLE, MPI_MIN, world);
      if (rmin < 1e300 && rmin > 0.)
        neighbor->register_contact_dist_factor(
            1. + 2.*std::max(std::min(max_reach, 0.5*rmin), MIN_REACH_MARGIN*rmin)/(2.*rmin));
    }

    void beginPass(SurfacesIntersectData&, ForceData&, ForceData&)
    {
      // the contact distance factor is final once the run is set up
      reach_factor = neighbor->contactDistanceFactor - 1.;
    }
    void endPass(SurfacesIntersectData&, ForceData&, ForceData&) {}
    void endSurfacesIntersect(SurfacesIntersectData&, ForceData&, ForceData&) {}

    // Overlapping surfaces. The normal model has applied kn*delta + damping.
    // Kept small so that it inlines into the pair loop: an unbonded or broken
    // contact then costs one test of its state.
    void surfacesIntersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      if (sidata.is_wall || !sidata.contact_history) return;
      const double state = sidata.contact_history[history_offset];
      if (state == SlakingBond::BOND_INTACT ||
          (state == SlakingBond::BOND_NONE && forming_now(sidata))) {
        if (planar) bonded_intersect<2>(sidata, i_forces, j_forces);
        else bonded_intersect<3>(sidata, i_forces, j_forces);
      }
    }

    // Surfaces apart, within the contact distance: only bonds act here.
    void surfacesClose(SurfacesCloseData & scdata, ForceData & i_forces, ForceData & j_forces)
    {
      if (scdata.is_wall || !scdata.contact_history) return;
      const double state = scdata.contact_history[history_offset];
      if (state == SlakingBond::BOND_INTACT ||
          (state == SlakingBond::BOND_NONE && forming_now(scdata))) {
        if (planar) bonded_close<2>(scdata, i_forces, j_forces);
        else bonded_close<3>(scdata, i_forces, j_forces);
      } else if (state != SlakingBond::BOND_NONE && scdata.contact_flags) {
        *scdata.contact_flags &= ~CONTACT_COHESION_MODEL;
      }
    }

    // dimension 2 with fix enforce2d on all atoms (set at each run's init)
    bool is_planar() const { return planar; }

    // pair_loop bonded's vector blocks (bond_block_kernel.h): every type pair's
    // law for them, indexed as type_pairs (dt left to the caller), gathered at
    // each run's init; false when this run's law is outside what they step
    // (water softening, an envelope other than the shifted one, rolling with
    // a stiffness override or damping).
    bool block_laws(std::vector<SlakingBond::BlockLaw> & laws) const
    {
      if (softening || envelope != SlakingBond::ENVELOPE_SHIFTED) return false;
      laws.assign(type_pairs.size(), SlakingBond::BlockLaw());
      for (int a = 1; a < ntypes_1; a++)
        for (int b = 1; b < ntypes_1; b++) {
          const int type_pair = a*ntypes_1 + b;
          const TypePair &t = type_pairs[type_pair];
          SlakingBond::BlockLaw &law = laws[type_pair];
          if (rolling.active() &&
              !rolling.plain_width(type_pair, law.rolling_width_ratio, law.rolling_kn))
            return false;
          law.kn = t.bond.kn;
          law.kt = t.bond.kt;
          law.tensile_strength = t.bond.envelope.tensile_strength;
          law.shear_strength = t.bond.envelope.shear_strength;
          law.friction = t.bond.envelope.friction;
          law.gamma_n = t.gamma_n;
          law.gamma_t = t.gamma_t;
          law.absolute_damping = absolute_damping;
          law.dt = 0.;
        }
      return true;
    }
    // rolling_friction bond/width: intact bonds roll in this model's step
    bool rolls() const { return rolling.active(); }
    // form_bonds asked for bonds in this run: a pair apart may bond (forming_now)
    bool forms_bonds() const { return forming; }
    // the lean paths' IntactPair::type_pair is a row of this model's tables
    // (and the rolling's) when they have the stride of the caller's
    bool type_pairs_have_stride(int stride) const
    {
      return ntypes_1 == stride && (!rolling.active() || rolling.type_pair_stride() == stride);
    }

    // pair_loop bonded, once per pass before the lean paths: what they read
    // of the pass, looked up once (update->dt is three loads away)
    void begin_intact_pass(bool update_history)
    {
      intact_dt = update_history ? update->dt : 0.;
      step_dt = update->dt;
      reach_checked_each_step = !update_history || radii_can_change;
    }

    // pair_loop bonded's reach bound (bond_reach_kernel.h). At each run's
    // set-up pass the loop hands over the largest reach of the intact bonds
    // on its neighbour list (bond_reach of each history line; water only
    // weakens, so the dry t_mu bounds it); the run's bound is the largest
    // over the ranks, as bonds move between them. While form_bonds forms
    // bonds in the run there is none: a new bond's reach is unknown to it.
    double bond_reach(const double *line, int itype, int jtype) const
    {
      return reach(&line[history_offset], type_pair(itype, jtype));
    }

    void set_bonds_max_reach(double local_max)
    {
      MPI_Allreduce(&local_max, &bonds_max_reach, 1, MPI_DOUBLE, MPI_MAX, world);
      if (forming) bonds_max_reach = -1.;
    }

    // this step, on this rank: vmax, rmin over its local and ghost atoms
    bool reach_checks_proven(double vmax, double rmin) const
    {
      return SlakingBond::reach_checks_proven(bonds_max_reach, vmax, update->dt,
                                              neighbor->contactDistanceFactor - 1., rmin);
    }

    // pair_loop bitwise's path for an intact bond in contact (pair_gran_bonded.h):
    // bonded_intersect's arithmetic on the pair's values, with the surface and
    // normal models' results given (i_forces, j_forces hold the normal force).
    // Returns false when the step needs bonded_intersect itself (a break, or a
    // reach or step check that fails), having written nothing that
    // bonded_intersect does not write alike: the caller then runs the models.
    // True: the caller sets the models' contact flags (CONTACT_COHESION_MODEL
    // among them). ROLLS: rolls(), known to the caller's loop.
    template<int DIM, bool ROLLS>
    inline __attribute__((always_inline))
    bool intact_contact_step(const IntactContact & c, ForceData & i_forces,
                             ForceData & j_forces)
    {
      double * const hist = &c.history[history_offset];
      double * const shear = &c.history[shear_offset];
      const TypePair &t = type_pairs[c.type_pair];
      SlakingBond::BondParams wet;
      if (softening) soften(t, c.i, c.j, hist, wet);
      const SlakingBond::BondParams &bond = softening ? wet : t.bond;
      SlakingBond::BondKinematics k;
      k.overlap = c.deltan;
      k.vn = c.vn;
      k.vt[0] = c.vt[0]; k.vt[1] = c.vt[1]; k.vt[2] = c.vt[2];
      k.en[0] = c.en[0]; k.en[1] = c.en[1]; k.en[2] = c.en[2];
      k.gamma_n = c.gamman;
      k.gamma_t = c.gammat;
      k.dt = intact_dt;
      const SlakingBond::BondMemory m = memory(hist, shear);
      const SlakingBond::BondStepResult r = SlakingBond::bond_step<DIM>(bond, m, k);
      if (reach_checked_each_step && !within_reach(hist, t, c.radsum, 0.)) return false;
      if (r.state != SlakingBond::BOND_INTACT) return false;
      if (c.computeflag && !within_reach_next_step(c.radsum, -k.overlap, k.vn, step_dt))
        return false;

      const double fn_reference = -t.bond.kn*m.ref_overlap;
      if (c.update_history)
        for (int d = 0; d < 3; d++) shear[d] = r.shear[d];
      hist[SlakingBond::SLOT_NORMAL_FORCE] = r.fn_elastic;
      apply<DIM>(c.en, fn_reference, r.ft[0], r.ft[1], r.ft[2], c.cri, c.crj, i_forces, j_forces);
      if (ROLLS) {
        const double fn_eff = SlakingRolling::effective_normal_force(
            r.fn_elastic, true, hist[SlakingBond::SLOT_TENSILE_CAPACITY]);
        rolling.step<false, DIM>(c.type_pair, c.radi, c.radj, c.update_history, intact_dt,
                                 c.history, 1., c.en, fn_eff, c.omega_i, c.omega_j, i_forces,
                                 j_forces);
      }
      return true;
    }

    // pair_loop bitwise's path for an intact bond at a gap: bonded_close's
    // arithmetic on the pair's values (delta = x_i - x_j, rsq its square,
    // vi, vj the velocities, mi, mj the masses). Returns false as
    // intact_contact_step does; true: the bond's forces are in i_forces, j_forces.
    template<int DIM, bool ROLLS>
    inline __attribute__((always_inline))
    bool intact_gap_step(const IntactPair & c, const double *delta, double rsq,
                         const double *vi, const double *vj, double mi, double mj,
                         ForceData & i_forces, ForceData & j_forces)
    {
      SlakingBond::PairContact pc;
      intact_kinematics<DIM>(c.type_pair, delta, rsq, c.radi, c.radj, vi, vj, c.omega_i,
                             c.omega_j, SlakingDEM::reduced_mass(mi, mj), pc);
      IntactStep s;
      if (!step_intact<DIM, false>(c, pc, s)) return false;
      const SlakingBond::BondStepResult &r = s.result;
      apply<DIM>(pc.k.en, r.fn_elastic + r.fn_damping, r.ft[0], r.ft[1], r.ft[2], pc.cri, pc.crj,
                 i_forces, j_forces);
      if (ROLLS)
        rolling.step<false, DIM>(c.type_pair, c.radi, c.radj, c.update_history, intact_dt,
                                 c.history, 1., pc.k.en, s.fn_rolling, c.omega_i, c.omega_j,
                                 i_forces, j_forces);
      return true;
    }

    // pair_loop bonded's path for an intact bond, in contact or at a gap: the
    // bond's step on the pure kernels (bond_pair_kernel.h) after its
    // intact_kinematics pc (the pair's m*: the caller's plain per-atom
    // masses), as the bond law defines it, in one arithmetic for both: the
    // normal force is kn*(overlap - ref_overlap) - gamma_n*vn, the shear force
    // the spring's and its damping, and the rolling moment's torque is folded
    // into out's torques. Not bit for bit the models' path, which adds Hooke's
    // kn*overlap and the bond's -kn*ref_overlap apart (pair_loop bitwise is).
    // Returns false as intact_contact_step does, having written nothing; true:
    // the step's forces are in out, the history updated. PROVEN:
    // reach_checks_proven holds for this step, and the reach checks are left
    // out (they would pass).
    template<int DIM, bool ROLLS, bool PROVEN>
    inline __attribute__((always_inline))
    bool intact_bond_step(const IntactPair & c, const SlakingBond::PairContact & pc,
                          SlakingBond::PairForces & out)
    {
      IntactStep s;
      if (!step_intact<DIM, PROVEN>(c, pc, s)) return false;
      const SlakingBond::BondStepResult &r = s.result;
      out = SlakingBond::pair_forces<DIM>(pc.k.en, r.fn_elastic + r.fn_damping, r.ft[0], r.ft[1],
                                          r.ft[2], pc.cri, pc.crj);
      if (ROLLS) {
        double moment[3];
        rolling.moment_step<false, DIM>(c.type_pair, c.radi, c.radj, c.update_history,
                                        intact_dt, c.history, pc.k.en, s.fn_rolling, c.omega_i,
                                        c.omega_j, moment);
        for (int d = DIM == 2 ? 2 : 0; d < 3; d++) {
          out.torque_i[d] -= moment[d];
          out.torque_j[d] += moment[d];
        }
      }
      return true;
    }

    // The first half of an intact bond's step, what its history does not
    // enter: its kinematics (pair_kinematics) and its damping. delta = x_i -
    // x_j, rsq its square; meff: the pair's m*.
    template<int DIM>
    inline __attribute__((always_inline))
    void intact_kinematics(int type_pair, const double *delta, double rsq, double radi,
                           double radj, const double *vi, const double *vj, const double *wi,
                           const double *wj, double meff, SlakingBond::PairContact & pc) const
    {
      const double r_dist = std::sqrt(rsq);
      SlakingBond::pair_kinematics<DIM>(delta, r_dist, radi + radj - r_dist, radi, radj, vi, vj,
                                        wi, wj, pc.k, pc.cri, pc.crj);
      const TypePair &t = type_pairs[type_pair];
      const double damping_mass = absolute_damping ? 1. : meff;
      pc.k.gamma_n = damping_mass*t.gamma_n;
      pc.k.gamma_t = damping_mass*t.gamma_t;
      pc.k.dt = intact_dt;
    }

  private:
    // The second half of an intact bond's step, on its pair's intact_kinematics
    // pc, in contact or at a gap (the two paths above): bond_step, the reach
    // checks, and the spring and normal force written to the history line.
    // false: the step needs the models' path (a break or a failing check),
    // nothing written.
    struct IntactStep {
      SlakingBond::BondStepResult result;
      double fn_rolling;   // the rolling cap's effective normal force
    };

    template<int DIM, bool PROVEN>
    inline __attribute__((always_inline))
    bool step_intact(const IntactPair & c, const SlakingBond::PairContact & pc, IntactStep & s)
    {
      double * const hist = &c.history[history_offset];
      double * const shear = &c.history[shear_offset];
      const double overlap = pc.k.overlap;
      const TypePair &t = type_pairs[c.type_pair];
      SlakingBond::BondParams wet;
      if (softening) soften(t, c.i, c.j, hist, wet);
      const SlakingBond::BondParams &bond = softening ? wet : t.bond;

      s.result = SlakingBond::bond_step<DIM>(bond, memory(hist, shear), pc.k);
      if (!PROVEN) {
        const double gap = overlap < 0. ? -overlap : 0.;
        if (reach_checked_each_step && !within_reach(hist, t, c.radsum, gap)) return false;
      }
      if (s.result.state != SlakingBond::BOND_INTACT) return false;
      if (!PROVEN && c.computeflag && !within_reach_next_step(c.radsum, -overlap, pc.k.vn, step_dt))
        return false;
      if (c.update_history)
        for (int d = 0; d < 3; d++) shear[d] = s.result.shear[d];
      hist[SlakingBond::SLOT_NORMAL_FORCE] = s.result.fn_elastic;
      s.fn_rolling = SlakingRolling::effective_normal_force(
          s.result.fn_elastic, true, hist[SlakingBond::SLOT_TENSILE_CAPACITY]);
      return true;
    }

    // The bond's step on a touching pair and on a pair at a gap, defined in
    // cohesion_model_bond_linear.cpp (not inlined: one call per bond).
    template<int DIM>
    __attribute__((noinline))
    void bonded_intersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces);
    template<int DIM>
    __attribute__((noinline))
    void bonded_close(SurfacesCloseData & scdata, ForceData & i_forces, ForceData & j_forces);

    ContactModelBase *cmb;
    int history_offset;  // first of this model's slots (slaking_layout.h)
    int shear_offset;    // the shear spring: tangential bond/history's slots
    double **tensile_strength;
    double **shear_strength;
    double **coeff_frict;
    double **k_n, **k_t, **gamma_n, **gamma_t;
    bool envelope_cutoff, envelope_slip;
    double gap_tolerance;
    bool absolute_damping, tangential_damping;
    bool forming;         // form_bonds asked for bonds in this run (run 0)
    bool radii_can_change;  // a fix varies radii in this run: the covered distance moves
    bool planar;          // dimension 2 with fix enforce2d: every pair lies in the xy plane
    double reach_factor;  // contact distance factor - 1, fixed within a run
    // begin_intact_pass: the increments' time step (0 in passes that must not
    // change state), the step's, and whether within_reach runs every step
    double intact_dt, step_dt;
    bool reach_checked_each_step;
    double bonds_max_reach;  // the run's reach bound, -1: none (set_bonds_max_reach)
    SlakingBond::Envelope envelope;
    FixPropertyAtom *fix_events;
    Fix *fix_phase;
    FixPropertyAtom *fix_theta;        // fix moisture's water content, NULL without it
    FixPropertyAtom *fix_water_phase;  // its per-particle phase, when no swell/shrink fix
    bool softening;                    // fix moisture and wet strengths: the envelope softens
    BondWidthRolling rolling;          // active with rolling_friction bond/width: rolls intact bonds

    // What a bond of a type pair needs each step, gathered at each run's init
    // from the properties: one look-up per bond instead of one per property.
    struct TypePair {
      SlakingBond::BondParams bond;
      double tensile_capacity;  // at zero shear, for rolling_friction bond/width
      double tensile_reach;     // t_mu/kn: the gap at which a bond breaks in tension
      double gamma_n, gamma_t;  // per unit m* (or absolute); gamma_t 0 with tangential_damping off
      double tensile_wet, shear_wet;  // t_mu, c_mu at theta = 1 (softening only)
    };
    std::vector<TypePair> type_pairs;  // (ntypes+1)^2 for the types the tables cover
    int ntypes_1;
    FixPropertyAtom *fix_broken_pairs;  // breaks per type pair; NULL with one atom type

    const TypePair &type_pair(int itype, int jtype) const { return type_pairs[itype*ntypes_1 + jtype]; }

    // Water softens the envelope (fix moisture): wet strengths per type pair, read
    // only when both they and a moisture fix exist; water only weakens.
    void connect_water(PropertyRegistry & registry)
    {
      fix_theta = static_cast<FixPropertyAtom*>(modify->find_fix_property(
          SlakingNames::PROPERTY_MOISTURE_THETA, "property/atom", "scalar",
          0, 0, "cohesion bond/linear", false));
      const char *names[2] = { "bondTensileStrengthWet", "bondShearStrengthWet" };
      bool given[2];
      for (int w = 0; w < 2; w++)
        given[w] = modify->find_fix_property(names[w], "property/global", "peratomtypepair",
                                             0, 0, "cohesion bond/linear", false) != NULL;
      softening = fix_theta && (given[0] || given[1]);
      if (!fix_theta && (given[0] || given[1]) && comm->me == 0)
        error->warning(FLERR, "cohesion bond/linear: wet bond strengths are defined but there "
                       "is no fix moisture: bonds keep their dry strengths");
      if (!softening) return;
      double **wet_strength[2] = { NULL, NULL };
      if (given[0]) {
        registry.registerProperty(names[0], &MODEL_PARAMS::createBondTensileStrengthWet);
        registry.connect(names[0], wet_strength[0], "cohesion bond/linear");
      }
      if (given[1]) {
        registry.registerProperty(names[1], &MODEL_PARAMS::createBondShearStrengthWet);
        registry.connect(names[1], wet_strength[1], "cohesion bond/linear");
      }
      for (int a = 1; a < ntypes_1; a++)
        for (int b = 1; b < ntypes_1; b++) {
          TypePair &t = type_pairs[a*ntypes_1 + b];
          const double dry[2] = { t.bond.envelope.tensile_strength, t.bond.envelope.shear_strength };
          double wet[2];
          for (int w = 0; w < 2; w++) {
            wet[w] = given[w] ? wet_strength[w][a][b] : dry[w];
            const std::string msg = SlakingMoisture::validate_softening(names[w], dry[w], wet[w]);
            if (!msg.empty()) {
              char where[64];
              snprintf(where, sizeof(where), " (N, atom types %d %d)", a, b);
              error->all(FLERR, ("cohesion bond/linear: " + msg + where).c_str());
            }
          }
          t.tensile_wet = wet[0];
          t.shear_wet = wet[1];
        }
    }

    // The bond's parameters at the pair's water content (mean of its two
    // particles, linear between dry and wet); the capacity that rolling
    // friction bond/width reads follows. Returns the pair's theta.
    double soften(const TypePair &t, int i, int j, double *hist, SlakingBond::BondParams &wet) const
    {
      const double *theta = fix_theta->vector_atom;
      const double th = SlakingMoisture::pair_theta(theta[i], theta[j]);
      wet = t.bond;
      wet.envelope.tensile_strength = SlakingMoisture::softened(
          t.bond.envelope.tensile_strength, t.tensile_wet, th);
      wet.envelope.shear_strength = SlakingMoisture::softened(
          t.bond.envelope.shear_strength, t.shear_wet, th);
      hist[SlakingBond::SLOT_TENSILE_CAPACITY] = SlakingBond::tensile_capacity_at_zero_shear(wet.envelope);
      return th;
    }

    // A bond between two particles swells when one of them takes up water and
    // neither loses it (and the reverse); between a swelling and a shrinking
    // particle, or two steady ones, its break counts as 'other'.
    int water_phase(int i, int j) const
    {
      const double *ph = fix_water_phase->vector_atom;
      const bool up = ph[i] == SwellShrink::SWELLING || ph[j] == SwellShrink::SWELLING;
      const bool down = ph[i] == SwellShrink::SHRINKING || ph[j] == SwellShrink::SHRINKING;
      return up && !down ? SwellShrink::SWELLING : down && !up ? SwellShrink::SHRINKING
                                                                 : SwellShrink::NOT_STARTED;
    }

    // Breaks per type pair, a per-atom property beside bondEvents (whose columns
    // keep their meaning), in restarts. One atom type needs none: compute
    // bond/stats then reports the breaks of bondEvents as those of (1,1).
    void connect_broken_type_pairs()
    {
      fix_broken_pairs = NULL;
      if (atom->ntypes < 2) return;
      const int n = SlakingBond::n_type_pairs(atom->ntypes);
      const char *name = SlakingNames::PROPERTY_BROKEN_TYPE_PAIRS;
      fix_broken_pairs = static_cast<FixPropertyAtom*>(modify->find_fix_property(
          name, "property/atom", "vector", n, 0, "cohesion bond/linear", false));
      if (fix_broken_pairs) return;
      std::vector<const char*> arg = {name, "all", "property/atom", name, "vector",
                                      "yes", "no", "no"};
      arg.resize(arg.size() + n, "0.");
      fix_broken_pairs = modify->add_fix_property_atom(static_cast<int>(arg.size()),
                                                       const_cast<char**>(arg.data()),
                                                       "cohesion bond/linear");
    }

    // The planar kernels leave z out of a bond's kinematics, so every particle
    // must lie in one plane: enforce2d keeps each one's z, but LIGGGHTS 3.8's
    // read_data takes any z in 2D.
    void require_one_plane() const
    {
      double local[2] = { -1e300, -1e300 }, range[2];  // -(smallest z), largest z
      for (int i = 0; i < atom->nlocal; i++) {
        local[0] = std::max(local[0], -atom->x[i][2]);
        local[1] = std::max(local[1], atom->x[i][2]);
      }
      MPI_Allreduce(local, range, 2, MPI_DOUBLE, MPI_MAX, world);
      if (range[1] == -1e300 || -range[0] == range[1]) return;
      char msg[320];
      snprintf(msg, sizeof(msg), "cohesion bond/linear: in 2D (dimension 2, fix enforce2d) every "
               "particle must have the same z, but z runs from %g to %g; give every particle "
               "z = 0 in the data file", -range[0], range[1]);
      error->all(FLERR, msg);
    }

    // Intact bonds anywhere: each formation and each break is counted once, on
    // one atom, in bondEvents, which migrates with atoms and is in restarts.
    bool bonds_exist() const
    {
      double formed_minus_broken = 0., total = 0.;
      double * const * const events = fix_events->array_atom;
      for (int i = 0; i < atom->nlocal; i++)
        formed_minus_broken += events[i][SlakingBond::EVENT_FORMED]
            - events[i][SlakingBond::EVENT_BROKEN_TENSION] - events[i][SlakingBond::EVENT_BROKEN_SHEAR];
      MPI_Allreduce(&formed_minus_broken, &total, 1, MPI_DOUBLE, MPI_SUM, world);
      return total > 0.5;
    }

    // The rolling resistance of an intact bond (rolling_friction bond/width),
    // its capacity from the bond's elastic normal force and tensile capacity.
    // Inlined into the bond's step: a call here costs as much as the rolling.
    inline __attribute__((always_inline))
    void roll(SurfacesCloseData & d, const double *en, double fn_elastic, const double *hist,
              const double *wi, const double *wj, ForceData & i_forces, ForceData & j_forces) const
    {
      const double fn_eff = SlakingRolling::effective_normal_force(
          fn_elastic, true, hist[SlakingBond::SLOT_TENSILE_CAPACITY]);
      rolling.step<false>(d, en, fn_eff, wi, wj, i_forces, j_forces);
    }

    static SlakingBond::BondMemory memory(const double *hist, const double *shear)
    {
      SlakingBond::BondMemory m;
      m.ref_overlap = hist[SlakingBond::SLOT_REF_OVERLAP];
      m.shear[0] = shear[0]; m.shear[1] = shear[1]; m.shear[2] = shear[2];
      return m;
    }

    void require_non_negative(const char *name, double value, int a, int b, const char *unit)
    {
      if (value >= 0.) return;
      char msg[256];
      snprintf(msg, sizeof(msg), "cohesion bond/linear: %s = %g %s for atom types %d %d, "
               "but it must be >= 0", name, value, unit, a, b);
      error->all(FLERR, msg);
    }

    bool forming_now(const SurfacesCloseData & d) const { return forming && d.computeflag; }

    // Each pair is seen on both ranks when it straddles them (newton off):
    // count it where tag ordering says so, on the local atom i.
    bool counts_here(const SurfacesCloseData & d) const
    {
      return d.j < atom->nlocal || atom->tag[d.i] > atom->tag[d.j];
    }

    // A new bond takes over the pair's shear spring (the same slots), so
    // forming it never changes a force; a gap bond starts with none and
    // records its gap as its stress-free reference.
    void form_bond(SurfacesCloseData & d, double *hist, double ref_overlap)
    {
      const TypePair &t = type_pair(d.itype, d.jtype);
      hist[SlakingBond::SLOT_STATE] = SlakingBond::BOND_INTACT;
      hist[SlakingBond::SLOT_REF_OVERLAP] = std::min(ref_overlap, 0.);
      hist[SlakingBond::SLOT_TENSILE_CAPACITY] = t.tensile_capacity;
      if (ref_overlap < 0.) {
        double * const shear = &d.contact_history[shear_offset];
        shear[0] = shear[1] = shear[2] = 0.;
      }
      check_reach(d, hist, t, std::max(-ref_overlap, 0.));
      if (counts_here(d)) {
        double * const events = fix_events->array_atom[d.i];
        events[SlakingBond::EVENT_FORMED] += 1.;
        if (ref_overlap < 0.) events[SlakingBond::EVENT_FORMED_AT_GAP] += 1.;
      }
    }

    // out of line: a break is rare, and the bond's step keeps its registers
    __attribute__((noinline, cold))
    void record_break(SurfacesCloseData & d, double *hist, SlakingBond::BondState mode,
                      double theta)
    {
      hist[SlakingBond::SLOT_STATE] = mode;
      hist[SlakingBond::SLOT_REF_OVERLAP] = 0.;  // a broken pair is an ordinary contact
      hist[SlakingBond::SLOT_NORMAL_FORCE] = 0.;
      hist[SlakingBond::SLOT_TENSILE_CAPACITY] = 0.;
      if (!counts_here(d)) return;
      double * const events = fix_events->array_atom[d.i];
      events[mode == SlakingBond::BOND_BROKEN_TENSION ? SlakingBond::EVENT_BROKEN_TENSION
                                                       : SlakingBond::EVENT_BROKEN_SHEAR] += 1.;
      const int phase = fix_phase ? static_cast<int>(fix_phase->compute_vector(0))
                      : fix_water_phase ? water_phase(d.i, d.j) : SwellShrink::NOT_STARTED;
      if (theta > 0.) events[SlakingBond::EVENT_BROKEN_WET] += 1.;
      events[phase == SwellShrink::SWELLING ? SlakingBond::EVENT_BROKEN_SWELLING
             : phase == SwellShrink::SHRINKING ? SlakingBond::EVENT_BROKEN_SHRINKING
             : SlakingBond::EVENT_BROKEN_OTHER] += 1.;
      if (fix_broken_pairs)
        fix_broken_pairs->array_atom[d.i][SlakingBond::type_pair_index(d.itype, d.jtype,
                                                                        atom->ntypes)] += 1.;
    }

    // The gap an intact bond can open before it breaks: its reference gap plus t_mu/kn.
    static double reach(const double *hist, const TypePair &t)
    {
      return -hist[SlakingBond::SLOT_REF_OVERLAP] + t.tensile_reach;
    }

    // An intact bond must stay within the contact distance until it breaks,
    // or its history (the bond) would vanish uncounted. Checked when it forms,
    // at each run's setup, and every step while a fix varies radii (the
    // covered distance shrinks with them); otherwise nothing it depends on
    // changes within a run. A bond that can open more than half the radius
    // sum (huge t_mu/kn, not registered in full) is fine while its actual gap
    // stays below half the covered distance; check_step guards every step.
    bool within_reach(const double *hist, const TypePair &t, double radsum, double gap) const
    {
      const double bond_can_open = reach(hist, t);
      const double covered = (neighbor->contactDistanceFactor - 1.)*radsum;
      return bond_can_open < covered || (bond_can_open > 0.5*radsum && gap < 0.5*covered);
    }

    void check_reach(const SurfacesCloseData & d, const double *hist, const TypePair &t, double gap)
    {
      if (within_reach(hist, t, d.radsum, gap)) return;
      const double bond_can_open = reach(hist, t);
      const double cdf = neighbor->contactDistanceFactor;
      const double covered = (cdf - 1.)*d.radsum;
      char msg[512];
      if (bond_can_open > 0.5*d.radsum) {
        snprintf(msg, sizeof(msg), "cohesion bond/linear: the intact bond between atoms %d and "
                 "%d has opened a gap of %g m, half of the %g m the contact distance factor %g "
                 "covers for these radii; it would break only at a gap of %g m (reference gap + "
                 "t_mu/kn). Set 'neigh_modify contact_distance_factor %g' (or larger), or lower "
                 "bondTensileStrength.", atom->tag[d.i], atom->tag[d.j], gap, covered,
                 cdf, bond_can_open, 1. + 4.*gap/d.radsum);
        error->one(FLERR, msg);
      }
      snprintf(msg, sizeof(msg), "cohesion bond/linear: the bond between atoms %d and %d can "
               "open a gap of %g m before it breaks (reference gap + t_mu/kn), but the contact "
               "distance factor %g covers only %g m for these radii. Set 'neigh_modify "
               "contact_distance_factor %g' (or larger) before the run.",
               atom->tag[d.i], atom->tag[d.j], bond_can_open, cdf, covered,
               1. + 2.*bond_can_open/d.radsum);
      error->one(FLERR, msg);
    }

    // An intact bond must still be within the contact distance next step, or it
    // would leave the neighbour list unseen: its bond would vanish uncounted.
    // vn > 0 is separation; twice this step's separation allows for acceleration.
    // Also checked in setup passes, where velocities set by the script are known.
    // A kinematic jump (fix move starting from rest) escapes it: compute
    // bond/stats then reports the vanished bond.
    bool within_reach_next_step(double radsum, double gap, double vn, double dt) const
    {
      const double covered = reach_factor*radsum;
      const double next_gap = gap + 2.*std::max(vn, 0.)*dt;
      return next_gap < covered;
    }

    void check_step(const SurfacesCloseData & d, double gap, double vn)
    {
      if (!within_reach_next_step(d.radsum, gap, vn, update->dt)) step_error(d, gap, vn);
    }

    __attribute__((noinline, cold))
    void step_error(const SurfacesCloseData & d, double gap, double vn)
    {
      const double covered = reach_factor*d.radsum;
      const double next_gap = gap + 2.*std::max(vn, 0.)*update->dt;
      char msg[512];
      snprintf(msg, sizeof(msg), "cohesion bond/linear: the intact bond between atoms %d and %d "
               "(gap %g m) separates by %g m per step and could leave the contact distance "
               "(%g m, contact distance factor %g) before it is evaluated again, losing the "
               "bond uncounted. Reduce the time step or set 'neigh_modify "
               "contact_distance_factor %g' (or larger).", atom->tag[d.i], atom->tag[d.j],
               gap, vn*update->dt, covered, reach_factor + 1., 1. + 2.*next_gap/d.radsum);
      error->one(FLERR, msg);
    }

    // The bond's force and torques (bond_pair_kernel.h) added to the pair's.
    // ft as scalars: the bond step's result then stays in registers.
    template<int DIM>
    static inline __attribute__((always_inline))
    void apply(const double *normal, double fn, double ftx, double fty, double ftz,
               double cri, double crj, ForceData & i_forces, ForceData & j_forces)
    {
      const SlakingBond::PairForces p =
          SlakingBond::pair_forces<DIM>(normal, fn, ftx, fty, ftz, cri, crj);
      for (int c = 0; c < DIM; c++) {
        i_forces.delta_F[c] += p.force[c];
        j_forces.delta_F[c] -= p.force[c];
      }
      const int first_torque = DIM == 2 ? 2 : 0;  // planar: about z alone
      for (int c = first_torque; c < 3; c++) {
        i_forces.delta_torque[c] += p.torque_i[c];
        j_forces.delta_torque[c] += p.torque_j[c];
      }
    }
  };

}
}

#endif // COHESION_MODEL_BOND_LINEAR_H_
#endif
