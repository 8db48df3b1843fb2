/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    cohesion bond/linear: the linear contact bond (tensile strength t_mu,
    shear strength c_mu, Mohr-Coulomb envelope) for
      pair_style gran model hooke/stiffness tangential bond/history cohesion bond/linear

    Where the bonded shear spring lives: in this model's own history slots
    (bond_shear_*). Stock tangential history cannot carry a bond: it caps at
    mu*|Fn| and forgets its spring at a gap. While a bond is intact this model
    applies the bond's elastic shear force and the tangential viscous damping
    -gammat*vt together, and tangential bond/history (tangential_model_bond_history.h)
    does nothing for it. With stock tangential history (also accepted: the
    same physics to rounding, slower) this model leaves the damping to it and
    holds its spring at zero (its slots are set so that its own increment
    lands on 0). An unbonded or broken contact never touches the stock slots:
    it is exactly stock tangential history. On a shear break in compression
    the capped bond spring is handed to the stock slots. The stock slots
    follow this model's slots in the history (the cohesion model is
    constructed right before the tangential one).

    Bonds form only through the form_bonds command (bond_linear_formation.h).
    Physics: bond_envelope_kernel.h. Docs: docs/cohesion_bond_linear.txt.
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
#include "bond_envelope_kernel.h"
#include "bond_linear_formation.h"

namespace MODEL_PARAMS
{
  inline static MatrixProperty* createBondTensileStrength(PropertyRegistry & registry, const char * caller, bool)
  { return createPerTypePairProperty(registry, "bondTensileStrength", caller); }

  inline static MatrixProperty* createBondShearStrength(PropertyRegistry & registry, const char * caller, bool)
  { return createPerTypePairProperty(registry, "bondShearStrength", caller); }
}

namespace LIGGGHTS {
namespace ContactModels {

  template<>
  class CohesionModel<COHESION_BOND_LINEAR> : public CohesionModelBase {

    // smallest reach registered for the contact distance, in units of the
    // smallest radius: room for one step's separation of a bond about to break
    static constexpr double MIN_REACH_MARGIN = 0.05;

    // history slots, in this order
    enum { SLOT_STATE = 0, SLOT_REF_OVERLAP, SLOT_SHEAR, SLOT_NORMAL_FORCE = SLOT_SHEAR + 3,
           SLOT_TENSILE_CAPACITY, N_SLOTS };

  public:
    CohesionModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      CohesionModelBase(lmp, hsetup, c),
      cmb(c), tensile_strength(NULL), shear_strength(NULL), coeff_frict(NULL),
      k_n(NULL), k_t(NULL), gamma_n(NULL), gamma_t(NULL),
      envelope_cutoff(false), envelope_slip(false), gap_tolerance(0.),
      absolute_damping(false), tangential_damping(true), on_stock_tangential(false),
      fix_events(NULL), fix_phase(NULL),
      request(&SlakingBond::formation_request(lmp)), ntypes_1(0)
    {
      history_offset = hsetup->add_history_value("bond_state", "0");
      hsetup->add_history_value("bond_ref_overlap", "0");
      hsetup->add_history_value("bond_shear_x", "1");
      hsetup->add_history_value("bond_shear_y", "1");
      hsetup->add_history_value("bond_shear_z", "1");
      hsetup->add_history_value("bond_normal_force", "0");
      hsetup->add_history_value("bond_tensile_capacity", "0");
      tangential_offset = history_offset + N_SLOTS;
      c->add_history_offset("bond_state", history_offset);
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
    }

    void connectToProperties(PropertyRegistry & registry)
    {
      if (cmb->is_wall()) return;  // walls are never bonded: nothing to read

      PairGran *pg = dynamic_cast<PairGran*>(force->pair);
      on_stock_tangential = pg && pg->contact_match("tangential", "history");
      if (!pg || !pg->contact_match("normal", "hooke/stiffness") ||
          !(on_stock_tangential || pg->contact_match("tangential", "bond/history")))
        error->all(FLERR, "cohesion bond/linear requires 'model hooke/stiffness tangential "
                   "bond/history' (the paper's linear springs; 'tangential history' also works, "
                   "slower)");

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

      const int ntypes = atom->ntypes;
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
          t.envelope.tensile_strength = tensile_strength[a][b];
          t.envelope.shear_strength = shear_strength[a][b];
          t.envelope.friction = coeff_frict[a][b];
          t.envelope.envelope = envelope;
          t.tensile_capacity = SlakingBond::tensile_capacity_at_zero_shear(t.envelope);
          t.tensile_reach = tensile_strength[a][b]*force->nktv2p/k_n[a][b];
          t.kn = k_n[a][b]/force->nktv2p;
          t.kt = k_t[a][b]/force->nktv2p;
          t.gamma_n = gamma_n[a][b];
          t.gamma_t = tangential_damping ? gamma_t[a][b] : 0.;
          max_reach = std::max(max_reach, gap_tolerance + t.tensile_reach);
        }

      // Persistence at a gap: surfacesClose sees pairs within cdf*(ri+rj); the
      // factor 2 leaves room for particles shrinking during a run. Bonds check
      // it again every step (check_reach). A reach beyond half the smallest
      // radius (huge t_mu/kn) is not registered: it would blow the neighbour
      // cutoff up to the box size; such bonds check their actual gap instead.
      // A tiny reach (t_mu -> 0) gets a margin: a pair that jumps from overlap
      // past the covered gap in one step is never seen at a gap, so its bond
      // would vanish without being counted as broken (check_step guards it).
      double rmin_local = 1e300, rmin = 1e300;
      for (int i = 0; i < atom->nlocal; i++) rmin_local = std::min(rmin_local, atom->radius[i]);
      MPI_Allreduce(&rmin_local, &rmin, 1, MPI_DOUBLE, MPI_MIN, world);
      if (rmin < 1e300 && rmin > 0.)
        neighbor->register_contact_dist_factor(
            1. + 2.*std::max(std::min(max_reach, 0.5*rmin), MIN_REACH_MARGIN*rmin)/(2.*rmin));

      fix_events = static_cast<FixPropertyAtom*>(modify->find_fix_property(
          "bondEvents", "property/atom", "vector", SlakingBond::N_BOND_EVENTS, 0,
          "cohesion bond/linear", false));
      if (!fix_events) {
        const char *arg[] = {"bondEvents", "all", "property/atom", "bondEvents", "vector",
                             "yes", "no", "no", "0.", "0.", "0.", "0.", "0."};
        fix_events = modify->add_fix_property_atom(13, const_cast<char**>(arg), "cohesion bond/linear");
      }
      fix_phase = modify->find_fix_style_strict("swell/shrink", 0);
    }

    void beginPass(SurfacesIntersectData&, ForceData&, ForceData&) {}
    void endPass(SurfacesIntersectData&, ForceData&, ForceData&) {}
    void endSurfacesIntersect(SurfacesIntersectData&, ForceData&, ForceData&) {}

    // Overlapping surfaces. The normal model has applied kn*delta + damping.
    // Kept small so that it inlines into the pair loop: an unbonded or broken
    // contact then costs one test of its state (bench/README.md, section 3).
    void surfacesIntersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      if (sidata.is_wall || !sidata.contact_history) return;
      const double state = sidata.contact_history[history_offset];
      if (state == SlakingBond::BOND_INTACT ||
          (state == SlakingBond::BOND_NONE && formation_requested(sidata)))
        bonded_intersect(sidata, i_forces, j_forces);
    }

    // Surfaces apart, within the contact distance: only bonds act here.
    void surfacesClose(SurfacesCloseData & scdata, ForceData & i_forces, ForceData & j_forces)
    {
      if (scdata.is_wall || !scdata.contact_history) return;
      const double state = scdata.contact_history[history_offset];
      if (state == SlakingBond::BOND_INTACT ||
          (state == SlakingBond::BOND_NONE && formation_requested(scdata))) {
        bonded_close(scdata, i_forces, j_forces);
      } else if (state != SlakingBond::BOND_NONE && scdata.contact_flags) {
        *scdata.contact_flags &= ~CONTACT_COHESION_MODEL;
      }
    }

  private:
    __attribute__((noinline))
    void bonded_intersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      double * const hist = &sidata.contact_history[history_offset];
      const bool update_history = sidata.computeflag && sidata.shearupdate;

      if (hist[SLOT_STATE] == SlakingBond::BOND_NONE) form_bond(sidata, hist, 0.);

      double * const tangential_shear = &sidata.contact_history[tangential_offset];
      const double dt = update->dt;
      const double * const en = sidata.en;
      double * const shear = &hist[SLOT_SHEAR];
      if (update_history) advance_shear(shear, sidata.vtr1, sidata.vtr2, sidata.vtr3, en, dt);

      const TypePair &t = type_pair(sidata.itype, sidata.jtype);
      const SlakingBond::EnvelopeParams &p = t.envelope;
      const double kn = sidata.kn, kt = sidata.kt;
      const double fn_elastic = kn*(sidata.deltan - hist[SLOT_REF_OVERLAP]);
      const double ft_trial = kt*std::sqrt(shear[0]*shear[0] + shear[1]*shear[1] + shear[2]*shear[2]);
      const SlakingBond::BondVerdict v = SlakingBond::evaluate_bond(p, fn_elastic, ft_trial, false);
      check_reach(sidata, hist, t, 0.);

      // a gap bond is stress-free at its reference: add the pre-load difference
      const double fn_reference = -kn*hist[SLOT_REF_OVERLAP];
      sidata.Fn += fn_reference;
      if (update_history && v.state != SlakingBond::BOND_INTACT) {
        // shear break in compression (a tension break needs a gap): Fn stays,
        // the stock spring takes the capped shear from the next increment on
        for (int k = 0; k < 3; k++) tangential_shear[k] = v.shear_scale*shear[k];
        tangential_shear[0] -= sidata.vtr1*dt;
        tangential_shear[1] -= sidata.vtr2*dt;
        tangential_shear[2] -= sidata.vtr3*dt;
        record_break(sidata, hist, v.state);
        const double no_shear[3] = { 0., 0., 0. };
        apply(sidata, fn_reference, no_shear, i_forces, j_forces);
        return;
      }

      if (sidata.computeflag) check_step(sidata, -sidata.deltan, sidata.vn, dt);
      if (update_history) {
        if (v.shear_scale != 1.)  // the slip envelope slides
          for (int k = 0; k < 3; k++) shear[k] *= v.shear_scale;
        if (on_stock_tangential) {
          // stock spring: its own increment of this step brings it to exactly 0
          tangential_shear[0] = -sidata.vtr1*dt;
          tangential_shear[1] = -sidata.vtr2*dt;
          tangential_shear[2] = -sidata.vtr3*dt;
        }
      }
      hist[SLOT_NORMAL_FORCE] = fn_elastic;
      hist[SLOT_TENSILE_CAPACITY] = t.tensile_capacity;
      const double scale = update_history ? -kt : -kt*v.shear_scale;
      // the tangential damping, unless stock tangential history adds it
      const double gammat = on_stock_tangential ? 0. : sidata.gammat;
      const double ft[3] = { scale*shear[0] - gammat*sidata.vtr1, scale*shear[1] - gammat*sidata.vtr2,
                             scale*shear[2] - gammat*sidata.vtr3 };
      if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_COHESION_MODEL;
      apply(sidata, fn_reference, ft, i_forces, j_forces);
    }

    // an intact bond at a gap, or an unbonded pair while form_bonds runs
    __attribute__((noinline))
    void bonded_close(SurfacesCloseData & scdata, ForceData & i_forces, ForceData & j_forces)
    {
      double * const hist = &scdata.contact_history[history_offset];
      const double r = std::sqrt(scdata.rsq);
      const double deltan = scdata.radsum - r;

      if (hist[SLOT_STATE] == SlakingBond::BOND_NONE) {
        if (-deltan > gap_tolerance) return;
        form_bond(scdata, hist, deltan);
      }

      const bool update_history = scdata.computeflag && scdata.shearupdate;
      const int i = scdata.i, j = scdata.j;
      const int itype = scdata.itype, jtype = scdata.jtype;
      const double rinv = 1./r;
      const double en[3] = { scdata.delta[0]*rinv, scdata.delta[1]*rinv, scdata.delta[2]*rinv };

      // relative velocity at the contact point (midpoint of the gap), as the
      // surface model computes it for overlapping pairs
      const double * const vi = atom->v[i];
      const double * const vj = atom->v[j];
      const double * const wi = atom->omega[i];
      const double * const wj = atom->omega[j];
      const double vr[3] = { vi[0]-vj[0], vi[1]-vj[1], vi[2]-vj[2] };
      const double vn = vr[0]*en[0] + vr[1]*en[1] + vr[2]*en[2];
      const double cri = scdata.radi - 0.5*deltan;
      const double crj = scdata.radj - 0.5*deltan;
      double wr[3];
      for (int k = 0; k < 3; k++) wr[k] = (cri*wi[k] + crj*wj[k])*rinv;
      const double * const d = scdata.delta;
      const double vtr[3] = {
        vr[0] - vn*en[0] - (d[2]*wr[1] - d[1]*wr[2]),
        vr[1] - vn*en[1] - (d[0]*wr[2] - d[2]*wr[0]),
        vr[2] - vn*en[2] - (d[1]*wr[0] - d[0]*wr[1]) };

      const double dt = update->dt;
      double * const shear = &hist[SLOT_SHEAR];
      if (update_history) advance_shear(shear, vtr[0], vtr[1], vtr[2], en, dt);

      const TypePair &t = type_pair(itype, jtype);
      const SlakingBond::EnvelopeParams &p = t.envelope;
      const double kn = t.kn, kt = t.kt;
      const double fn_elastic = kn*(deltan - hist[SLOT_REF_OVERLAP]);
      const double ft_trial = kt*std::sqrt(shear[0]*shear[0] + shear[1]*shear[1] + shear[2]*shear[2]);
      const SlakingBond::BondVerdict v = SlakingBond::evaluate_bond(p, fn_elastic, ft_trial, true);
      check_reach(scdata, hist, t, -deltan);

      if (update_history && v.state != SlakingBond::BOND_INTACT) {
        // any break at a gap: no force from now on
        record_break(scdata, hist, v.state);
        for (int k = 0; k < 3; k++) shear[k] = 0.;
        if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_COHESION_MODEL;
        return;
      }
      if (scdata.computeflag) check_step(scdata, -deltan, vn, dt);
      if (update_history && v.shear_scale != 1.)  // the slip envelope slides
        for (int k = 0; k < 3; k++) shear[k] *= v.shear_scale;
      const double scale = update_history ? 1. : v.shear_scale;

      // viscous damping as the normal and tangential models apply it in contact
      const double mi = atom->rmass[i], mj = atom->rmass[j];
      const double meff = mi*mj/(mi + mj);
      const double gn = absolute_damping ? t.gamma_n : meff*t.gamma_n;
      const double gt = absolute_damping ? t.gamma_t : meff*t.gamma_t;

      const double fn = fn_elastic - gn*vn;
      double ft[3];
      for (int k = 0; k < 3; k++) ft[k] = -kt*scale*shear[k] - gt*vtr[k];
      hist[SLOT_NORMAL_FORCE] = fn_elastic;
      hist[SLOT_TENSILE_CAPACITY] = t.tensile_capacity;

      // the tangential part makes the torques, about the contact point
      const double tor[3] = { en[1]*ft[2] - en[2]*ft[1], en[2]*ft[0] - en[0]*ft[2], en[0]*ft[1] - en[1]*ft[0] };
      for (int k = 0; k < 3; k++) {
        const double f = fn*en[k] + ft[k];
        i_forces.delta_F[k] += f;
        j_forces.delta_F[k] -= f;
        i_forces.delta_torque[k] -= cri*tor[k];
        j_forces.delta_torque[k] -= crj*tor[k];
      }
      scdata.has_force_update = true;
      if (scdata.contact_flags) *scdata.contact_flags |= CONTACT_COHESION_MODEL;
    }

    ContactModelBase *cmb;
    int history_offset;
    int tangential_offset;
    double **tensile_strength;
    double **shear_strength;
    double **coeff_frict;
    double **k_n, **k_t, **gamma_n, **gamma_t;
    bool envelope_cutoff, envelope_slip;
    double gap_tolerance;
    bool absolute_damping, tangential_damping;
    bool on_stock_tangential;  // tangential history, not bond/history: see the header
    SlakingBond::Envelope envelope;
    FixPropertyAtom *fix_events;
    Fix *fix_phase;
    SlakingBond::FormationRequest *request;  // stable: map elements never move

    // What a bond of a type pair needs each step, gathered at each run's init
    // from the properties: one look-up per bond instead of one per property.
    struct TypePair {
      SlakingBond::EnvelopeParams envelope;
      double tensile_capacity;  // at zero shear, for rolling_friction bond/width
      double tensile_reach;     // t_mu/kn: the gap at which a bond breaks in tension
      double kn, kt;            // force/length
      double gamma_n, gamma_t;  // per unit m* (or absolute); gamma_t 0 with tangential_damping off
    };
    std::vector<TypePair> type_pairs;  // (ntypes+1)^2, index itype*(ntypes+1) + jtype
    int ntypes_1;

    const TypePair &type_pair(int itype, int jtype) const { return type_pairs[itype*ntypes_1 + jtype]; }

    void require_non_negative(const char *name, double value, int a, int b, const char *unit)
    {
      if (value >= 0.) return;
      char msg[256];
      snprintf(msg, sizeof(msg), "cohesion bond/linear: %s = %g %s for atom types %d %d, "
               "but it must be >= 0", name, value, unit, a, b);
      error->all(FLERR, msg);
    }

    // incremental shear spring of tangential history, rotated into the tangent plane
    static void advance_shear(double *shear, double v1, double v2, double v3,
                              const double *en, double dt)
    {
      shear[0] += v1*dt;
      shear[1] += v2*dt;
      shear[2] += v3*dt;
      const double rsht = shear[0]*en[0] + shear[1]*en[1] + shear[2]*en[2];
      for (int k = 0; k < 3; k++) shear[k] -= rsht*en[k];
    }

    bool formation_requested(const SurfacesCloseData & d) const
    {
      return d.computeflag && request->active;
    }

    // Each pair is seen on both ranks when it straddles them (newton off):
    // count it where tag ordering says so, on the local atom i.
    bool counts_here(const SurfacesCloseData & d) const
    {
      return d.j < atom->nlocal || atom->tag[d.i] > atom->tag[d.j];
    }

    // A new bond takes over the stock tangential spring, so forming it never
    // changes a force; a gap bond records its gap as its stress-free reference.
    void form_bond(SurfacesCloseData & d, double *hist, double ref_overlap)
    {
      double * const tangential_shear = &d.contact_history[tangential_offset];
      hist[SLOT_STATE] = SlakingBond::BOND_INTACT;
      hist[SLOT_REF_OVERLAP] = std::min(ref_overlap, 0.);
      for (int k = 0; k < 3; k++) {
        hist[SLOT_SHEAR + k] = ref_overlap < 0. ? 0. : tangential_shear[k];
        tangential_shear[k] = 0.;
      }
      if (counts_here(d)) {
        request->formed_local++;
        if (ref_overlap < 0.) request->formed_at_gap_local++;
        fix_events->array_atom[d.i][SlakingBond::EVENT_FORMED] += 1.;
      }
    }

    void record_break(SurfacesCloseData & d, double *hist, SlakingBond::BondState mode)
    {
      hist[SLOT_STATE] = mode;
      hist[SLOT_REF_OVERLAP] = 0.;  // a broken pair is an ordinary contact
      hist[SLOT_NORMAL_FORCE] = 0.;
      hist[SLOT_TENSILE_CAPACITY] = 0.;
      if (!counts_here(d)) return;
      double * const events = fix_events->array_atom[d.i];
      events[mode == SlakingBond::BOND_BROKEN_TENSION ? SlakingBond::EVENT_BROKEN_TENSION
                                                       : SlakingBond::EVENT_BROKEN_SHEAR] += 1.;
      if (fix_phase) {
        const int phase = static_cast<int>(fix_phase->compute_vector(0));
        if (phase == SlakingBond::PHASE_SWELLING) events[SlakingBond::EVENT_BROKEN_SWELLING] += 1.;
        if (phase == SlakingBond::PHASE_SHRINKING) events[SlakingBond::EVENT_BROKEN_SHRINKING] += 1.;
      }
    }

    // An intact bond must stay within the contact distance until it breaks,
    // or its history (the bond) would vanish uncounted. A bond that can open
    // more than half the radius sum (huge t_mu/kn, not registered in full) is
    // fine while its actual gap stays below half the covered distance: a pair
    // moves far less than that in one step.
    void check_reach(const SurfacesCloseData & d, const double *hist, const TypePair &t, double gap)
    {
      const double reach = -hist[SLOT_REF_OVERLAP] + t.tensile_reach;
      const double covered = (neighbor->contactDistanceFactor - 1.)*d.radsum;
      if (reach < covered) return;
      char msg[512];
      if (reach > 0.5*d.radsum) {
        if (gap < 0.5*covered) return;
        snprintf(msg, sizeof(msg), "cohesion bond/linear: the intact bond between atoms %d and "
                 "%d has opened a gap of %g m, half of the %g m the contact distance factor %g "
                 "covers for these radii; it would break only at a gap of %g m (reference gap + "
                 "t_mu/kn). Set 'neigh_modify contact_distance_factor %g' (or larger), or lower "
                 "bondTensileStrength.", atom->tag[d.i], atom->tag[d.j], gap, covered,
                 neighbor->contactDistanceFactor, reach, 1. + 4.*gap/d.radsum);
        error->one(FLERR, msg);
      }
      snprintf(msg, sizeof(msg), "cohesion bond/linear: the bond between atoms %d and %d can "
               "open a gap of %g m before it breaks (reference gap + t_mu/kn), but the contact "
               "distance factor %g covers only %g m for these radii. Set 'neigh_modify "
               "contact_distance_factor %g' (or larger) before the run.",
               atom->tag[d.i], atom->tag[d.j], reach, neighbor->contactDistanceFactor, covered,
               1. + 2.*reach/d.radsum);
      error->one(FLERR, msg);
    }

    // An intact bond must still be within the contact distance next step, or it
    // would leave the neighbour list unseen: its bond would vanish uncounted.
    // vn > 0 is separation; twice this step's separation allows for acceleration.
    // Also checked in setup passes, where velocities set by the script are known.
    // A kinematic jump (fix move starting from rest) escapes it: compute
    // bond/stats then reports the vanished bond.
    void check_step(const SurfacesCloseData & d, double gap, double vn, double dt)
    {
      const double covered = (neighbor->contactDistanceFactor - 1.)*d.radsum;
      const double next_gap = gap + 2.*std::max(vn, 0.)*dt;
      if (next_gap < covered) return;
      char msg[512];
      snprintf(msg, sizeof(msg), "cohesion bond/linear: the intact bond between atoms %d and %d "
               "(gap %g m) separates by %g m per step and could leave the contact distance "
               "(%g m, contact distance factor %g) before it is evaluated again, losing the "
               "bond uncounted. Reduce the time step or set 'neigh_modify "
               "contact_distance_factor %g' (or larger).", atom->tag[d.i], atom->tag[d.j],
               gap, vn*dt, covered, neighbor->contactDistanceFactor, 1. + 2.*next_gap/d.radsum);
      error->one(FLERR, msg);
    }

    // fn along the normal (no lever arm), ft in the tangent plane (makes the torques)
    void apply(SurfacesIntersectData & sidata, double fn, const double *ft,
               ForceData & i_forces, ForceData & j_forces)
    {
      // all values first, then the stores: the compiler cannot know that the
      // force data do not overlap sidata (saves its run-time overlap checks)
      const double en[3] = { sidata.en[0], sidata.en[1], sidata.en[2] };
      const double cri = sidata.cri, crj = sidata.crj;
      const double tor[3] = { en[1]*ft[2] - en[2]*ft[1], en[2]*ft[0] - en[0]*ft[2], en[0]*ft[1] - en[1]*ft[0] };
      const double f[3] = { fn*en[0] + ft[0], fn*en[1] + ft[1], fn*en[2] + ft[2] };
      for (int k = 0; k < 3; k++) {
        i_forces.delta_F[k] += f[k];
        j_forces.delta_F[k] -= f[k];
        i_forces.delta_torque[k] -= cri*tor[k];
        j_forces.delta_torque[k] -= crj*tor[k];
      }
    }
  };

}
}

#endif // COHESION_MODEL_BOND_LINEAR_H_
#endif
