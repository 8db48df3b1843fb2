/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    The pair path of the bonded combinations
      pair_style gran model hooke/stiffness tangential bond/history cohesion bond/linear
    with and without rolling_friction bond/width.

    PairGranBondedPath is what LIGGGHTS' pair-style factory creates for these
    two combinations (pair_gran_bonded.cpp registers it). Its keyword
    'pair_loop' picks, once, the loop that runs: 'bonded' (the default, and
    after read_restart), 'walk' and 'bitwise' are BondedPairLoop below; 'stock' is
    LIGGGHTS' own PairStyles::Granular<ContactModel<...>> (pair_gran_base.h),
    the code that ran these combinations before. Exactly one of them is
    built, so the history slots are registered once, in the same order.

    BondedPairLoop owns the same sub-models as stock's ContactModel, built,
    set up and called in the same order (contact_models.h), so the history
    layout, the settings, the checks and the restart format are the same.
    Unbonded and broken contacts are evaluated by the models' code. An
    intact bond, with 'bonded', takes the bond kernels' path (cohesion
    bond/linear's intact_bond_step on bond_pair_kernel.h, after the
    kinematics of all of the atom's bonds): the same physics in fewer
    operations, which differ from the models' in the last bit on a bond
    formed at a gap. With 'bitwise' it takes the lean paths
    (intact_contact, intact_gap): the models' operations in their order on
    the pair's values, without the set-up structs and the models' per-contact
    look-ups, bit for bit stock's (tests/styles/pair_loop/). Either falls back
    to the models' path whenever its step needs more (a break, a failing
    reach check). Pairs beyond the contact distance are skipped before any
    set-up, unbonded pairs apart get none of the set-up their models do not
    read, and the per-pair tests of features it does not support are
    replaced by one check per pass that stops the run and names them. Each
    pass is an instance for its dimension and for whether it is a time
    step's (pass<DIM, STEP>): the tests of those are made once per pass.
    In a planar run, 'bonded' steps the intact bonds through a bond index
    made at each neighbour build (step_indexed), in the walk's order, so
    with the walk's results bit for bit; 'walk' is 'bonded' without it.
    Docs: docs/pair_loop.txt.
------------------------------------------------------------------------- */

#ifndef PAIR_GRAN_BONDED_H_
#define PAIR_GRAN_BONDED_H_

#include <climits>
#include <cmath>
#include <cstring>
#include <stdint.h>
#include <string>
#include <vector>
#include "contact_models.h"
#include "fix_insert_stream.h"  // before pair_gran_base.h, which needs it
#include "pair_gran_base.h"
#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neighbor.h"
#include "neigh_list.h"
#include "pair_gran.h"
#include "update.h"
#include "type_pair_tables.h"

namespace LIGGGHTS {
namespace PairStyles {

using namespace LAMMPS_NS;
using namespace ContactModels;

template<int ROLLING>
struct BondedStyle {
  typedef GranStyle<HOOKE_STIFFNESS, TANGENTIAL_BOND_HISTORY, COHESION_BOND_LINEAR,
                    ROLLING, SURFACE_DEFAULT> Style;
};

// Stock's normal model with what the loop's intact-bond path needs of it in
// reach: its switches, and its per-type-pair coefficients as one flat table.
class BondedNormalModel : public NormalModel<HOOKE_STIFFNESS> {
public:
  BondedNormalModel(LAMMPS * lmp, IContactHistorySetup * hsetup, ContactModelBase * c) :
    NormalModel<HOOKE_STIFFNESS>(lmp, hsetup, c) {}

  struct Coefficients {
    double kn, gamma_n, gamma_t;  // kn in force/distance, as surfacesIntersect converts it
  };

  // surfacesIntersect is then kn*deltan - gamman*vn and its force, nothing else
  bool plain() const { return !limitForce && !elasticpotflag_ && !dissipatedflag_; }
  bool absolute() const { return absolute_damping; }
  bool damps_tangentially() const { return tangential_damping; }

  // the properties surfacesIntersect reads, at each run's init (after connectToProperties)
  void gather(std::vector<Coefficients> & table, int ntypes) const
  {
    const int n = ntypes + 1;
    table.assign(n*n, Coefficients());
    for (int a = 1; a <= ntypes; a++)
      for (int b = 1; b <= ntypes; b++) {
        Coefficients & c = table[a*n + b];
        c.kn = k_n[a][b]/force->nktv2p;
        c.gamma_n = gamma_n[a][b];
        c.gamma_t = gamma_t[a][b];
      }
  }
};

// Stock's ContactModel<Style> with its sub-models in reach of the loop:
// the same members, constructed and called in the same order.
template<int ROLLING>
class BondedContactModel : public ContactModelBase {
public:
  typedef typename BondedStyle<ROLLING>::Style Style;

  SurfaceModel<SURFACE_DEFAULT> surfaceModel;
  BondedNormalModel normalModel;
  CohesionModel<COHESION_BOND_LINEAR> cohesionModel;
  TangentialModel<TANGENTIAL_BOND_HISTORY> tangentialModel;
  RollingModel<ROLLING> rollingModel;

  BondedContactModel(LAMMPS * lmp, IContactHistorySetup * hsetup) :
    ContactModelBase(lmp, false),
    surfaceModel(lmp, hsetup, this),
    normalModel(lmp, hsetup, this),
    cohesionModel(lmp, hsetup, this),
    tangentialModel(lmp, hsetup, this),
    rollingModel(lmp, hsetup, this)
  {}

  void registerSettings(Settings & settings)
  {
    surfaceModel.registerSettings(settings);
    normalModel.registerSettings(settings);
    cohesionModel.registerSettings(settings);
    tangentialModel.registerSettings(settings);
    rollingModel.registerSettings(settings);
  }

  void postSettings(IContactHistorySetup * hsetup)
  {
    surfaceModel.postSettings(hsetup, this);
    normalModel.postSettings(hsetup, this);
    cohesionModel.postSettings(hsetup, this);
    tangentialModel.postSettings(hsetup, this);
    rollingModel.postSettings(hsetup, this);
  }

  void connectToProperties(PropertyRegistry & registry)
  {
    surfaceModel.connectToProperties(registry);
    normalModel.connectToProperties(registry);
    cohesionModel.connectToProperties(registry);
    tangentialModel.connectToProperties(registry);
    rollingModel.connectToProperties(registry);
  }

  void beginPass(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
  {
    surfaceModel.beginPass(sidata, i_forces, j_forces);
    normalModel.beginPass(sidata, i_forces, j_forces);
    cohesionModel.beginPass(sidata, i_forces, j_forces);
    tangentialModel.beginPass(sidata, i_forces, j_forces);
    rollingModel.beginPass(sidata, i_forces, j_forces);
  }

  void endPass(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
  {
    rollingModel.endPass(sidata, i_forces, j_forces);
    tangentialModel.endPass(sidata, i_forces, j_forces);
    cohesionModel.endPass(sidata, i_forces, j_forces);
    normalModel.endPass(sidata, i_forces, j_forces);
    surfaceModel.endPass(sidata, i_forces, j_forces);
  }

  // overlapping pair: stock's order (ContactModel::surfacesIntersect, then
  // endSurfacesIntersect, both no-ops of these surface and cohesion models
  // apart from this call sequence)
  inline void surfacesIntersect(SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
  {
    surfaceModel.surfacesIntersect(sidata, i_forces, j_forces);
    normalModel.surfacesIntersect(sidata, i_forces, j_forces);
    cohesionModel.surfacesIntersect(sidata, i_forces, j_forces);
    tangentialModel.surfacesIntersect(sidata, i_forces, j_forces);
    rollingModel.surfacesIntersect(sidata, i_forces, j_forces);
    surfaceModel.endSurfacesIntersect(sidata, NULL, i_forces.delta_F);
    cohesionModel.endSurfacesIntersect(sidata, i_forces, j_forces);
  }

  inline void surfacesClose(SurfacesCloseData & scdata, ForceData & i_forces, ForceData & j_forces)
  {
    surfaceModel.surfacesClose(scdata, i_forces, j_forces);
    normalModel.surfacesClose(scdata, i_forces, j_forces);
    cohesionModel.surfacesClose(scdata, i_forces, j_forces);
    tangentialModel.surfacesClose(scdata, i_forces, j_forces);
    rollingModel.surfacesClose(scdata, i_forces, j_forces);
  }

  void tally_pp(double val, int i, int j, int index) { surfaceModel.tally_pp(val, i, j, index); }
  void tally_pw(double val, int i, int j, int index) { surfaceModel.tally_pw(val, i, j, index); }

  bool contact_match(const std::string mtype, const std::string model)
  {
    ContactModels::Factory & f = ContactModels::Factory::instance();
    if (mtype == "surface") return Style::SURFACE == f.getSurfaceModelId(model);
    if (mtype == "normal") return Style::MODEL == f.getNormalModelId(model);
    if (mtype == "cohesion") return Style::COHESION == f.getCohesionModelId(model);
    if (mtype == "tangential") return Style::TANGENTIAL == f.getTangentialModelId(model);
    if (mtype == "rolling_friction") return Style::ROLLING == f.getRollingModelId(model);
    return false;
  }
};

// pair_loop bonded: the loop over the neighbour list of the bonded combinations
template<int ROLLING>
class BondedPairLoop : private Pointers, public IGranularPairStyle {
  typedef typename BondedStyle<ROLLING>::Style Style;

  BondedContactModel<ROLLING> cmodel;
  SurfacesIntersectData sidata;
  ForceData i_forces, j_forces;
  std::vector<BondedNormalModel::Coefficients> normal_coefficients;  // (ntypes+1)^2
  // An atom's neighbour that the kernel path's second half visits (pass): its
  // entry jj, and j and its bond's intact_kinematics if it is an intact bond.
  struct StagedBond {
    enum { OTHER = -1 };  // not an intact bond: the models' or lean paths
    SlakingBond::PairContact contact;
    int jj, j;
    bool touching;
  };
  std::vector<StagedBond> staged_bonds;  // in neighbour order, for one atom at a time
  int staged_room;                       // staged_bonds.size(), kept apart: one load per atom

  StagedBond * staged_bonds_for(int jnum)
  {
    if (staged_room < jnum) {
      staged_bonds.resize(jnum);
      staged_room = jnum;
    }
    return staged_bonds.data();
  }
  // The bond index (step_indexed): the neighbour list's entries as its last
  // build left them, in list order (by i's place, then the entry), the intact
  // bonds apart from the others. Rebuilt at the first indexed pass after each
  // build; the bonds' state stays in the contact history lines.
  struct IndexedPair {
    int ii, jj;  // i's place in the list, the entry's
    int i, j;
  };
  std::vector<IndexedPair> indexed_bonds, other_pairs;
  std::vector<int> walked_atoms;  // this step's atoms that the walk visits whole, by ii
  // Stale after any build: a pass on a build's step (neighbor->ago == 0) clears
  // index_current, and the build count catches a build no pass saw at once;
  // neither alone suffices, as the count restarts at each run's init.
  bool index_current;
  bigint index_build;  // neighbor->ncalls at the index's build
  enum { BOND_BLOCK = 16 };  // the bonds staged together (step_indexed)

  int ntypes_1;
  int bond_state_offset;
  int shear_offset, rolling_moment_offset;  // -1: no such slots
  // the lean paths index every model's type-pair table by one row, and the
  // rolling of an intact bond is known from ROLLING (set at each run's init)
  bool lean_tables;
  // pair_loop bitwise: intact bonds in stock's arithmetic, not the bond kernels'
  const bool bitwise;
  // pair_loop bonded: the kernel passes that pay for it step the bonds through
  // the bond index (step_indexed); pair_loop walk: never
  const bool indexed;
  bool index_reported;  // report_index has spoken
  // 3D: the CPU has AVX-512 (x86-64-v4) and every type pair's law suits the
  // vector blocks (step_block_in_lanes), set at each run's init, with the
  // laws by type pair (their dt set at each indexed pass)
  bool lanes_3d;
  std::vector<SlakingBond::BlockLaw> lane_laws;

  static const bool ROLLS = ROLLING != ROLLING_OFF;

public:
  BondedPairLoop(LAMMPS * lmp, PairGran * parent, bool bitwise, bool indexed) :
    Pointers(lmp), cmodel(lmp, parent), staged_room(0), index_current(false), index_build(-1),
    ntypes_1(0), bond_state_offset(-1), shear_offset(-1), rolling_moment_offset(-1),
    lean_tables(false), bitwise(bitwise), indexed(indexed), index_reported(false),
    lanes_3d(false) {}

  int64_t hashcode() { return Style::HASHCODE; }

  // as stock's Granular<>
  void settings(int nargs, char ** args, IContactHistorySetup * hsetup)
  {
    Settings settings(lmp);
    cmodel.registerSettings(settings);
    const bool success = settings.parseArguments(nargs, args);
    cmodel.postSettings(hsetup);
    if (!success) error->all(FLERR, settings.error_message.c_str());
  }

  void init_granular()
  {
    cmodel.connectToProperties(force->registry);
    // the types the registry's tables cover (type_pair_tables.h), not create_box's count
    const int ntypes = SlakingTables::covered_types(force->registry, "k_n", "pair_loop bonded");
    cmodel.normalModel.gather(normal_coefficients, ntypes);
    ntypes_1 = ntypes + 1;
    bond_state_offset = cmodel.get_history_offset(SlakingNames::HISTORY_BOND_STATE);
    shear_offset = cmodel.get_history_offset(SlakingNames::HISTORY_SHEAR);
    rolling_moment_offset = ROLLS ? cmodel.get_history_offset(SlakingNames::HISTORY_ROLLING_MOMENT) : -1;
    lean_tables = cmodel.cohesionModel.type_pairs_have_stride(ntypes_1) &&
                  cmodel.cohesionModel.rolls() == ROLLS;
    lanes_3d = SlakingBond::lanes_available() && lean_tables &&
               cmodel.cohesionModel.block_laws(lane_laws);
  }

  void write_restart_settings(FILE * fp)
  {
    const int64_t hash = Style::HASHCODE;
    fwrite(&hash, sizeof(int64_t), 1, fp);
  }

  void read_restart_settings(FILE * fp, int64_t hash)
  {
    if (comm->me != 0) return;
    int64_t selected = -1;
    const size_t n = fread(&selected, sizeof(int64_t), 1, fp);
    if (n != 1 || (hash != -1 ? hash : selected) != Style::HASHCODE)
      error->one(FLERR, "wrong pair style loaded!");
  }

  bool contact_match(const std::string mtype, const std::string model)
  { return cmodel.contact_match(mtype, model); }
  int get_history_offset(const std::string hname) { return cmodel.get_history_offset(hname); }
  double stressStrainExponent() { return cmodel.normalModel.stressStrainExponent(); }

  void compute_force(PairGran * pg, int eflag, int vflag, int addflag)
  {
    if (eflag || vflag) pg->ev_setup(eflag, vflag);
    else pg->evflag = pg->vflag_fdotr = 0;
    require_supported(pg);
    // a time step's pass: forces and history updated, no energy or virial tally
    const bool step = pg->computeflag() && pg->shearupdate() && !pg->evflag;
    const bool kernels = !bitwise && lean_tables && bond_state_offset >= 0;
    if (kernels && update->setupflag) {
      scan_bond_reach(pg);
      report_index(pg, addflag);
    }
    // the lists were built on this step: the index is of the last build
    if (neighbor->ago == 0) index_current = false;
    const bool proven = step && kernels && common_case(pg, addflag) && reach_checks_proven();
    if (cmodel.cohesionModel.is_planar()) {
      if (proven) pass<2, true, true>(pg, addflag);
      else if (step) pass<2, true, false>(pg, addflag);
      else pass<2, false, false>(pg, addflag);
    } else {
      if (proven) pass<3, true, true>(pg, addflag);
      else if (step) pass<3, true, false>(pg, addflag);
      else pass<3, false, false>(pg, addflag);
    }
  }

private:
  // Once, at the first run's set-up that will use it: that the steps of the
  // common case step the bonds through the bond index
  void report_index(PairGran * pg, int addflag)
  {
    const bool will_index = indexed && common_case(pg, addflag) &&
        index_pays(cmodel.cohesionModel.is_planar() ? 2 : 3);
    if (index_reported || !will_index || comm->me != 0) return;
    index_reported = true;
    const char * const msg = cmodel.cohesionModel.is_planar()
        ? "pair_loop bonded: a planar run: intact bonds are stepped through the bond index\n"
        : "pair_loop bonded: intact bonds are stepped through the bond index, 16 at a time in "
          "AVX-512 lanes\n";
    if (screen) fputs(msg, screen);
    if (logfile) fputs(msg, logfile);
  }

  // Each pair's m* from the per-atom masses alone: no rigid body's, no frozen group
  bool masses_are_plain(PairGran * pg) const
  {
    return atom->rmass && !(pg->fr_pair() && pg->mr_pair()) && !pg->freeze_group_bit();
  }

  // What a pass of the common case may take as given: plain masses, contact
  // flags and histories, stock's plain normal model, no compute
  // pair/gran/local pass. pass<DIM, true, true> tests none of these per atom
  // or pair.
  bool common_case(PairGran * pg, int addflag) const
  {
    return masses_are_plain(pg) && pg->listgranhistory && pg->listgranhistory->firstneigh &&
           pg->listgranhistory->firstdouble && !(pg->cpl() && addflag) &&
           cmodel.normalModel.plain();
  }

  // At each run's set-up pass, which sees every bond the run can step: the
  // largest reach of the intact bonds, for the reach bound (bond_reach_kernel.h)
  void scan_bond_reach(PairGran * pg)
  {
    double max_reach = -1.;
    if (pg->listgranhistory) {
      const NeighList * const list = pg->list;
      const int dnum = pg->dnum();
      const int * const type = atom->type;
      for (int ii = 0; ii < list->inum; ii++) {
        const int i = list->ilist[ii];
        const int * const jlist = list->firstneigh[i];
        const double * const hist = pg->listgranhistory->firstdouble[i];
        for (int jj = 0; jj < list->numneigh[i]; jj++) {
          const double * const line = &hist[dnum*jj];
          if (line[bond_state_offset] != SlakingBond::BOND_INTACT) continue;
          const int j = jlist[jj] & NEIGHMASK;
          max_reach = std::max(max_reach, cmodel.cohesionModel.bond_reach(line, type[i], type[j]));
        }
      }
    }
    cmodel.cohesionModel.set_bonds_max_reach(max_reach);
  }

  // This step, on this rank: whether the reach bound proves that every intact
  // bond passes its reach checks (one pass over the atoms' speeds and radii).
  bool reach_checks_proven() const
  {
    const int nall = atom->nlocal + atom->nghost;
    const double * const v = nall ? atom->v[0] : NULL;
    const double * const radius = atom->radius;
    double v2max = 0., rmin = 1e300;
    for (int i = 0; i < nall; i++) {
      v2max = std::max(v2max, v[3*i]*v[3*i] + v[3*i + 1]*v[3*i + 1] + v[3*i + 2]*v[3*i + 2]);
      rmin = std::min(rmin, radius[i]);
    }
    return cmodel.cohesionModel.reach_checks_proven(std::sqrt(v2max), rmin);
  }

  // One pass over the neighbour list. DIM 2: a planar run (cohesion
  // bond/linear's is_planar()), whose intact bonds take the planar lean paths.
  // STEP: a time step's pass (compute_force), its tests of the pass known.
  // PROVEN: a step's pass of the common case (common_case) whose intact bonds
  // are proven to pass their reach checks (reach_checks_proven): the kernel
  // path leaves them out, and nothing of the common case is tested again.
  template<int DIM, bool STEP, bool PROVEN>
  void pass(PairGran * pg, int addflag)
  {
    double ** const x = atom->x;
    double ** const v = atom->v;
    double ** const f = atom->f;
    double ** const omega = atom->omega;
    double ** const torque = atom->torque;
    const double * const radius = atom->radius;
    const double * const rmass = atom->rmass;
    const double * const mass = atom->mass;
    const int * const type = atom->type;
    const int * const mask = atom->mask;
    const int nlocal = atom->nlocal;
    const int newton_pair = force->newton_pair;

    const int inum = pg->list->inum;
    const int * const ilist = pg->list->ilist;
    const int * const numneigh = pg->list->numneigh;
    int ** const firstneigh = pg->list->firstneigh;
    int ** const first_contact_flag = pg->listgranhistory ? pg->listgranhistory->firstneigh : NULL;
    double ** const first_contact_hist = pg->listgranhistory ? pg->listgranhistory->firstdouble : NULL;
    const int dnum = pg->dnum();
    const int freeze_group_bit = pg->freeze_group_bit();
    const double * const mass_rigid = pg->fr_pair() ? pg->mr_pair() : NULL;
    const bool local_pass = pg->cpl() && addflag;  // compute pair/gran/local's pass
    const bool tally = !STEP && pg->evflag;
    const double contact_distance_sq = neighbor->contactDistanceFactor*neighbor->contactDistanceFactor;
    // j's force is added here when it is local or newton_pair is on
    const int j_added_below = newton_pair ? INT_MAX : nlocal;
    // the common case, one test per pair: per-atom masses, no rigid bodies, no frozen group
    const bool plain_masses = PROVEN || masses_are_plain(pg);

    // the pass starts from stock's state of these structs
    memset(&sidata, 0, sizeof(SurfacesIntersectData));
    i_forces.reset();
    j_forces.reset();
    sidata.area_ratio = 1.0;
    sidata.is_wall = false;
    sidata.computeflag = pg->computeflag();
    sidata.shearupdate = pg->shearupdate();
    const bool computeflag = STEP || sidata.computeflag;
    const bool update_history = STEP || (sidata.computeflag && sidata.shearupdate);
    // intact bonds take the lean paths (intact_contact, intact_gap_step) unless
    // the pass needs what only the models' path provides
    const bool lean = PROVEN || (first_contact_hist && bond_state_offset >= 0 && !local_pass &&
                                 cmodel.normalModel.plain() && lean_tables);
    // a pair apart that is not bonded then only has its flags and history reset
    const bool no_bond_forms = !(cmodel.cohesionModel.forms_bonds() && computeflag);
    // intact bonds take the bond kernels' path (intact_bond_step), in contact
    // and at a gap, unless stock's arithmetic is asked for
    const bool kernel_bonds = PROVEN || (lean && !bitwise && plain_masses);

    cmodel.beginPass(sidata, i_forces, j_forces);
    cmodel.cohesionModel.begin_intact_pass(update_history);

    // One atom's pairs, from its neighbour entry jj_from on (ii: its place in
    // the list; jj_from > 0 on the kernel path only, where the bond index
    // hands an atom over to this walk in the middle of its neighbours).
    auto visit_atom = [&](const int ii, const int jj_from) __attribute__((always_inline)) {
      const int i = ilist[ii];
      const double xtmp = x[i][0];
      const double ytmp = x[i][1];
      const double ztmp = x[i][2];
      const double radi = radius[i];
      const int itype = type[i];
      // what depends on i alone, read once for its neighbours (the int and
      // double stores of a pair may alias these arrays for the compiler)
      double mi = (PROVEN || rmass) ? rmass[i] : mass[itype];
      if (!PROVEN && mass_rigid && mass_rigid[i] > 0.0) mi = mass_rigid[i];
      const bool i_frozen = !PROVEN && (mask[i] & freeze_group_bit);
      const int itype_row = itype*ntypes_1;
      double * const vi = v[i];
      double * const wi = omega[i];
      double * const fi_sum = f[i];
      double * const ti_sum = torque[i];
      int * const contact_flags = (PROVEN || first_contact_flag) ? first_contact_flag[i] : NULL;
      double * const all_contact_hist = (PROVEN || first_contact_hist) ? first_contact_hist[i] : NULL;
      const int * const jlist = firstneigh[i];
      const int jnum = numneigh[i];
      sidata.i = i;
      sidata.radi = radi;

      // The kernel path in two halves: first, for all of i's intact bonds,
      // what their histories do not enter (intact_kinematics), then each
      // bond's step on its history. The bonds' square roots and divisions
      // then overlap with one another instead of lengthening each step's
      // chain of dependent operations (docs/pair_loop.txt). The first half
      // also skips the pairs beyond the contact distance and closes the
      // unbonded pairs apart, and lists the rest, in order, for the second.
      StagedBond * const staged = kernel_bonds ? staged_bonds_for(jnum) : NULL;
      int nwithin = 0;
      if (kernel_bonds)
        for (int jj = jj_from; jj < jnum; jj++) {
          const int j = jlist[jj] & NEIGHMASK;
          const double delta[3] = { xtmp - x[j][0], ytmp - x[j][1], ztmp - x[j][2] };
          const double rsq = delta[0]*delta[0] + delta[1]*delta[1] + delta[2]*delta[2];
          const double radj = radius[j];
          const double radsum = radi + radj;
          const bool touching = rsq < radsum*radsum;
          // both tests, one branch: pairs touching and at a gap mix in no order
          // that a predictor learns (bench/README.md)
          if (!(touching | (rsq < contact_distance_sq*radsum*radsum))) continue;
          double * const line = &all_contact_hist[dnum*jj];
          const bool intact = line[bond_state_offset] == SlakingBond::BOND_INTACT;
          if (!intact && !touching && no_bond_forms) {
            // no force, so its place among i's sums does not matter: closed here
            close_apart((PROVEN || contact_flags) ? &contact_flags[jj] : NULL, line);
            continue;
          }
          StagedBond & b = staged[nwithin++];
          b.touching = touching;
          b.jj = jj;
          b.j = StagedBond::OTHER;
          if (!intact) continue;
          b.j = j;
          bond_kinematics<DIM>(itype_row + type[j], delta, rsq, radi, radj, vi, v[j], wi, omega[j],
                               mi, rmass[j], b.contact);
        }

      const int nvisit = kernel_bonds ? nwithin : jnum;
      for (int visit = kernel_bonds ? 0 : jj_from; visit < nvisit; visit++) {
        const int jj = kernel_bonds ? staged[visit].jj : visit;
        if (kernel_bonds && staged[visit].j >= 0) {
          const StagedBond & b = staged[visit];
          const int j = b.j;
          SlakingBond::PairForces bond;
          if (bond_step<DIM, PROVEN>(i, j, itype_row + type[j], radi, radius[j], &all_contact_hist[dnum*jj],
                                     (PROVEN || contact_flags) ? &contact_flags[jj] : NULL, b.touching,
                                     computeflag, update_history, wi, omega[j], b.contact, fi_sum,
                                     ti_sum, f[j], torque[j], j < j_added_below, bond)) {
            if (tally)
              pg->ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, bond.force[0], bond.force[1],
                               bond.force[2], xtmp - x[j][0], ytmp - x[j][1], ztmp - x[j][2]);
            continue;
          }
          // a break or a failing check: the models' path below (the lean
          // paths are the models' arithmetic: they would fail alike)
        }
        const int j = jlist[jj] & NEIGHMASK;
        const double delx = xtmp - x[j][0];
        const double dely = ytmp - x[j][1];
        const double delz = ztmp - x[j][2];
        const double rsq = delx*delx + dely*dely + delz*delz;
        const double radj = radius[j];
        const double radsum = radi + radj;
        const bool touching = rsq < radsum*radsum;
        // beyond the contact distance no model is called: nothing to set up
        if (!(touching | (rsq < contact_distance_sq*radsum*radsum))) continue;

        const int jtype = type[j];
        double * const line = lean ? &all_contact_hist[dnum*jj] : NULL;
        const bool intact = lean && line[bond_state_offset] == SlakingBond::BOND_INTACT;
        // the bitwise lean paths: intact bonds that the kernels do not take
        const bool lean_intact = intact && !kernel_bonds;
        double r = 0., rinv = 0., mj = 0., meff = 0.;
        if (lean_intact && !touching) {
          IntactPair c;
          set_pair(c, i, j, itype_row + jtype, radi, radj, radsum, line,
                   contact_flags ? &contact_flags[jj] : NULL, computeflag, update_history,
                   wi, omega[j]);
          const double delta[3] = { delx, dely, delz };
          if (intact_gap<DIM>(c, delta, rsq, vi, v[j], rmass, fi_sum, ti_sum, f[j], torque[j],
                              j_added_below, nlocal, newton_pair, pg, tally))
            continue;
        } else if (lean && !touching && !intact && no_bond_forms) {
          close_apart(contact_flags ? &contact_flags[jj] : NULL, line);
          continue;
        }
        if (touching) {
          r = sqrt(rsq);
          rinv = 1.0/r;
          if (plain_masses) {
            mj = rmass[j];
            meff = mi*mj/(mi + mj);
          } else {
            mj = rmass ? rmass[j] : mass[jtype];
            if (mass_rigid && mass_rigid[j] > 0.0) mj = mass_rigid[j];
            meff = mi*mj/(mi + mj);
            if (i_frozen) meff = mj;
            if (mask[j] & freeze_group_bit) meff = mi;
          }
          if (lean_intact) {
            IntactContact c;
            set_pair(c, i, j, itype_row + jtype, radi, radj, radsum, line,
                     contact_flags ? &contact_flags[jj] : NULL, computeflag, update_history,
                     wi, omega[j]);
            c.en[0] = delx*rinv;
            c.en[1] = dely*rinv;
            c.en[2] = delz*rinv;
            ForceData fi, fj;
            const double delta[3] = { delx, dely, delz };
            if (intact_contact<DIM>(c, delta, r, rinv, meff, vi, v[j], fi, fj)) {
              if (computeflag) {
                add<DIM>(fi_sum, ti_sum, fi);
                if (j < j_added_below) add<DIM>(f[j], torque[j], fj);
              }
              if (tally)
                pg->ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fi.delta_F[0],
                                 fi.delta_F[1], fi.delta_F[2], delx, dely, delz);
              continue;
            }
          }
        }

        sidata.radj = radj;
        sidata.j = j;
        sidata.delta[0] = delx;
        sidata.delta[1] = dely;
        sidata.delta[2] = delz;
        sidata.rsq = rsq;
        sidata.radsum = radsum;
        sidata.contact_flags = contact_flags ? &contact_flags[jj] : NULL;
        sidata.contact_history = all_contact_hist ? &all_contact_hist[dnum*jj] : NULL;
        i_forces.reset();
        j_forces.reset();
        sidata.v_i = vi;
        sidata.v_j = v[j];
        sidata.itype = itype;
        sidata.jtype = jtype;

        if (touching) {
          sidata.r = r;
          sidata.rinv = rinv;
          sidata.meff = meff;
          sidata.mi = mi;
          sidata.mj = mj;
          sidata.en[0] = delx*rinv;
          sidata.en[1] = dely*rinv;
          sidata.en[2] = delz*rinv;
          sidata.omega_i = wi;
          sidata.omega_j = omega[j];
          cmodel.surfacesIntersect(sidata, i_forces, j_forces);
          sidata.has_force_update = true;
        } else {
          sidata.has_force_update = false;
          cmodel.surfacesClose(sidata, i_forces, j_forces);
          if (!sidata.has_force_update) continue;
        }

        // relax(i) of stock's loop is 1 here: no fix of this build sets it
        if (computeflag) {
          add<3>(fi_sum, ti_sum, i_forces);
          if (j < j_added_below) add<3>(f[j], torque[j], j_forces);
        }
        if (local_pass) pg->cpl_add_pair(sidata, i_forces);
        if (tally)
          pg->ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, i_forces.delta_F[0],
                           i_forces.delta_F[1], i_forces.delta_F[2],
                           sidata.delta[0], sidata.delta[1], sidata.delta[2]);
      }
    };

    if (PROVEN && indexed && index_pays(DIM)) step_indexed<DIM>(pg, no_bond_forms, visit_atom);
    else
      for (int ii = 0; ii < inum; ii++) visit_atom(ii, 0);

    cmodel.endPass(sidata, i_forces, j_forces);
    if (local_pass) pg->cpl_pair_finalize();
  }

  // Which kernel passes step the bonds through the index (step_indexed). In
  // 2D, where a disk has one or two bonds in its half of the list and the
  // walk's per-atom loops are short, so their branches set the time. In 3D
  // only with its bonds in vector lanes: the index's stream of entries costs
  // the walk's gain in large packings otherwise (bench/README.md, session 21).
  bool index_pays(int dim) const { return dim == 2 || lanes_3d; }


  // The kernel path's two halves of an intact bond, for the walk and the
  // bond index alike, so that both do the same operations on the same
  // values. The first: its intact_kinematics (delta = x_i - x_j).
  template<int DIM>
  inline __attribute__((always_inline))
  void bond_kinematics(int type_pair, const double *delta, double rsq, double radi, double radj,
                       const double *vi, const double *vj, const double *wi, const double *wj,
                       double mi, double mj, SlakingBond::PairContact & pc) const
  {
    cmodel.cohesionModel.template intact_kinematics<DIM>(type_pair, delta, rsq, radi, radj, vi, vj,
                                                         wi, wj, mi*mj/(mi + mj), pc);
  }

  // The second: its step on its history line, the flags the models set on
  // an intact bond, and its forces added (to j's when add_j) if computeflag.
  // false: the models' path (a break or a failing check), nothing written.
  template<int DIM, bool PROVEN>
  inline __attribute__((always_inline))
  bool bond_step(int i, int j, int type_pair, double radi, double radj, double *line, int *flags,
                 bool touching, bool computeflag, bool update_history, const double *wi,
                 const double *wj, const SlakingBond::PairContact & pc, double *fi, double *ti,
                 double *fj, double *tj, bool add_j, SlakingBond::PairForces & bond)
  {
    IntactPair c;
    set_pair(c, i, j, type_pair, radi, radj, radi + radj, line, flags, computeflag, update_history,
             wi, wj);
    if (!cmodel.cohesionModel.template intact_bond_step<DIM, ROLLS, PROVEN>(c, pc, bond)) return false;
    if (PROVEN || flags)
      *flags |= CONTACT_NORMAL_MODEL | CONTACT_COHESION_MODEL |
                (touching ? CONTACT_TANGENTIAL_MODEL : 0) | (ROLLS ? CONTACT_ROLLING_MODEL : 0);
    if (computeflag) add_bond<DIM>(fi, ti, fj, tj, add_j, bond);
    return true;
  }

  // The index's lists from the neighbour list and its contact histories.
  void build_index(PairGran * pg)
  {
    const NeighList * const list = pg->list;
    const double * const * const first_hist = pg->listgranhistory->firstdouble;
    const int dnum = pg->dnum();
    indexed_bonds.clear();
    other_pairs.clear();
    for (int ii = 0; ii < list->inum; ii++) {
      const int i = list->ilist[ii];
      for (int jj = 0; jj < list->numneigh[i]; jj++) {
        const IndexedPair p = { ii, jj, i, list->firstneigh[i][jj] & NEIGHMASK };
        if (first_hist[i][dnum*jj + bond_state_offset] == SlakingBond::BOND_INTACT)
          indexed_bonds.push_back(p);
        else
          other_pairs.push_back(p);
      }
    }
    index_build = neighbor->ncalls;
    index_current = true;
  }

  // A kernel pass of the common case, its reach checks proven, through the
  // bond index: the same operations as the walk (visit_atom) on every pair,
  // and every force added in the walk's order, so the same bits. First the
  // entries that were not intact bonds at the build: those apart that no
  // model acts on are closed (no force: their place does not matter), and an
  // atom with any other (a contact, a bond formed since) is walked whole in
  // its place. Then the indexed bonds, BOND_BLOCK at a time: their
  // kinematics, then their steps. A bond broken since the build, beyond the
  // contact distance or failing its step hands its atom over to the walk
  // from that entry on.
  template<int DIM, class VisitAtom>
  void step_indexed(PairGran * pg, bool no_bond_forms, VisitAtom & visit_atom)
  {
    if (!index_current || index_build != neighbor->ncalls) build_index(pg);
    // a rank without atoms or ghosts has nothing to step (and its arrays may be unallocated)
    if (atom->nlocal + atom->nghost == 0) return;
    // the per-atom arrays through their contiguous blocks, and restrict: the
    // stores of forces and histories cannot change positions or speeds
    const double * __restrict const x = atom->x[0];
    const double * __restrict const v = atom->v[0];
    double * __restrict const f = atom->f[0];
    const double * __restrict const omega = atom->omega[0];
    double * __restrict const torque = atom->torque[0];
    const double * __restrict const radius = atom->radius;
    const double * __restrict const rmass = atom->rmass;
    const int * __restrict const type = atom->type;
    const NeighList * const list = pg->list;
    int ** const first_flags = pg->listgranhistory->firstneigh;
    double ** const first_hist = pg->listgranhistory->firstdouble;
    const int dnum = pg->dnum();
    const double contact_distance_sq = neighbor->contactDistanceFactor*neighbor->contactDistanceFactor;
    const int j_added_below = force->newton_pair ? INT_MAX : atom->nlocal;

    walked_atoms.clear();
    int last_walked = -1;
    const int nothers = other_pairs.size();
    for (int k = 0; k < nothers; k++) {
      const IndexedPair & p = other_pairs[k];
      const int i = p.i, j = p.j;
      const double delta[3] = { x[3*i] - x[3*j], x[3*i + 1] - x[3*j + 1], x[3*i + 2] - x[3*j + 2] };
      const double rsq = delta[0]*delta[0] + delta[1]*delta[1] + delta[2]*delta[2];
      const double radsum = radius[i] + radius[j];
      const bool touching = rsq < radsum*radsum;
      if (!(touching | (rsq < contact_distance_sq*radsum*radsum)) || p.ii == last_walked) continue;
      double * const line = &first_hist[i][dnum*p.jj];
      if (line[bond_state_offset] != SlakingBond::BOND_INTACT && !touching && no_bond_forms) {
        close_apart(&first_flags[i][p.jj], line);
        continue;
      }
      walked_atoms.push_back(p.ii);
      last_walked = p.ii;
    }

    const int nbonds = indexed_bonds.size();
    const int nwalked = walked_atoms.size();
    if (DIM == 3)
      for (SlakingBond::BlockLaw & law : lane_laws) law.dt = update->dt;
    int next_walked = 0;
    int handed_over = -1;  // the ii whose remaining entries the walk has visited
    SlakingBond::PairContact contact[BOND_BLOCK];
    bool touching[BOND_BLOCK], within[BOND_BLOCK];
    for (int first = 0; first < nbonds; first += BOND_BLOCK) {
      const int n = std::min(int(BOND_BLOCK), nbonds - first);
      const IndexedPair * const block = &indexed_bonds[first];
      if (DIM == 3) {
        // a whole block of intact bonds whose atoms the walk does not visit:
        // in vector lanes, unless a bond needs the scalar kernels below
        while (next_walked < nwalked && walked_atoms[next_walked] < block[0].ii)
          visit_atom(walked_atoms[next_walked++], 0);
        if (n == BOND_BLOCK && handed_over < block[0].ii &&
            !(next_walked < nwalked && walked_atoms[next_walked] <= block[n - 1].ii) &&
            step_block_in_lanes(block, x, v, omega, radius, rmass, type, f, torque, first_hist,
                                first_flags, dnum, contact_distance_sq, j_added_below))
          continue;
      }
      for (int q = 0; q < n; q++) {
        const int i = block[q].i, j = block[q].j;
        const double delta[3] = { x[3*i] - x[3*j], x[3*i + 1] - x[3*j + 1], x[3*i + 2] - x[3*j + 2] };
        const double rsq = delta[0]*delta[0] + delta[1]*delta[1] + delta[2]*delta[2];
        const double radi = radius[i], radj = radius[j];
        const double radsum = radi + radj;
        touching[q] = rsq < radsum*radsum;
        within[q] = touching[q] | (rsq < contact_distance_sq*radsum*radsum);
        bond_kinematics<DIM>(type[i]*ntypes_1 + type[j], delta, rsq, radi, radj, &v[3*i], &v[3*j],
                             &omega[3*i], &omega[3*j], rmass[i], rmass[j], contact[q]);
      }
      for (int q = 0; q < n; q++) {
        const IndexedPair & b = block[q];
        while (next_walked < nwalked && walked_atoms[next_walked] < b.ii)
          visit_atom(walked_atoms[next_walked++], 0);
        if ((next_walked < nwalked && walked_atoms[next_walked] == b.ii) || b.ii == handed_over)
          continue;
        const int i = b.i, j = b.j;
        double * const line = &first_hist[i][dnum*b.jj];
        SlakingBond::PairForces bond;
        if (!(within[q] && line[bond_state_offset] == SlakingBond::BOND_INTACT &&
              bond_step<DIM, true>(i, j, type[i]*ntypes_1 + type[j], radius[i], radius[j], line,
                                   &first_flags[i][b.jj], touching[q], true, true, &omega[3*i],
                                   &omega[3*j], contact[q], &f[3*i], &torque[3*i], &f[3*j],
                                   &torque[3*j], j < j_added_below, bond))) {
          visit_atom(b.ii, b.jj);
          handed_over = b.ii;
        }
      }
    }
    while (next_walked < nwalked) visit_atom(walked_atoms[next_walked++], 0);
  }

  // A block of BOND_BLOCK intact 3D bonds stepped in vector lanes
  // (bond_block_kernel.h): the scalar kernels' operations, so the same bits,
  // and every force added in the walk's order. false, with nothing written:
  // a bond of the block is beyond the contact distance, not intact, of
  // another type pair than the first, or outside the envelope's fast test.
  SLAKING_LANES_TARGET
  bool step_block_in_lanes(const IndexedPair * block, const double * __restrict x,
                           const double * __restrict v, const double * __restrict omega,
                           const double * __restrict radius, const double * __restrict rmass,
                           const int * __restrict type, double * __restrict f,
                           double * __restrict torque, double ** first_hist, int ** first_flags,
                           int dnum, double contact_distance_sq, int j_added_below)
  {
    const int n = BOND_BLOCK;
    SlakingBond::BondBlock<BOND_BLOCK> b;
    double *lines[BOND_BLOCK];
    bool touching[BOND_BLOCK];
    const int type_pair = type[block[0].i]*ntypes_1 + type[block[0].j];
    bool plain = true;
    for (int q = 0; q < n; q++) {
      const int i = block[q].i, j = block[q].j;
      b.dx[q] = x[3*i] - x[3*j];
      b.dy[q] = x[3*i + 1] - x[3*j + 1];
      b.dz[q] = x[3*i + 2] - x[3*j + 2];
      const double rsq = b.dx[q]*b.dx[q] + b.dy[q]*b.dy[q] + b.dz[q]*b.dz[q];
      b.radi[q] = radius[i];
      b.radj[q] = radius[j];
      const double radsum = b.radi[q] + b.radj[q];
      touching[q] = rsq < radsum*radsum;
      double * const line = &first_hist[i][dnum*block[q].jj];
      lines[q] = line;
      plain &= (touching[q] | (rsq < contact_distance_sq*radsum*radsum)) &
               (line[bond_state_offset] == SlakingBond::BOND_INTACT) &
               (type[i]*ntypes_1 + type[j] == type_pair);
      b.vrx[q] = v[3*i] - v[3*j];
      b.vry[q] = v[3*i + 1] - v[3*j + 1];
      b.vrz[q] = v[3*i + 2] - v[3*j + 2];
      b.wix[q] = omega[3*i]; b.wiy[q] = omega[3*i + 1]; b.wiz[q] = omega[3*i + 2];
      b.wjx[q] = omega[3*j]; b.wjy[q] = omega[3*j + 1]; b.wjz[q] = omega[3*j + 2];
      b.mi[q] = rmass[i];
      b.mj[q] = rmass[j];
      b.ref_overlap[q] = line[bond_state_offset + SlakingBond::SLOT_REF_OVERLAP];
      b.tensile_capacity[q] = line[bond_state_offset + SlakingBond::SLOT_TENSILE_CAPACITY];
      b.shear_x[q] = line[shear_offset];
      b.shear_y[q] = line[shear_offset + 1];
      b.shear_z[q] = line[shear_offset + 2];
      if (ROLLS) {
        b.moment_x[q] = line[rolling_moment_offset];
        b.moment_y[q] = line[rolling_moment_offset + 1];
        b.moment_z[q] = line[rolling_moment_offset + 2];
      }
    }
    if (!plain || !SlakingBond::bond_block_step<BOND_BLOCK, ROLLS>(lane_laws[type_pair], b))
      return false;
    for (int q = 0; q < n; q++) {
      const int i = block[q].i, j = block[q].j;
      double * const line = lines[q];
      line[shear_offset] = b.new_shear_x[q];
      line[shear_offset + 1] = b.new_shear_y[q];
      line[shear_offset + 2] = b.new_shear_z[q];
      line[bond_state_offset + SlakingBond::SLOT_NORMAL_FORCE] = b.fn_elastic[q];
      if (ROLLS) {
        line[rolling_moment_offset] = b.new_moment_x[q];
        line[rolling_moment_offset + 1] = b.new_moment_y[q];
        line[rolling_moment_offset + 2] = b.new_moment_z[q];
      }
      first_flags[i][block[q].jj] |= CONTACT_NORMAL_MODEL | CONTACT_COHESION_MODEL |
          (touching[q] ? CONTACT_TANGENTIAL_MODEL : 0) | (ROLLS ? CONTACT_ROLLING_MODEL : 0);
      f[3*i] += b.fx[q]; f[3*i + 1] += b.fy[q]; f[3*i + 2] += b.fz[q];
      torque[3*i] += b.tix[q]; torque[3*i + 1] += b.tiy[q]; torque[3*i + 2] += b.tiz[q];
      if (j < j_added_below) {
        f[3*j] -= b.fx[q]; f[3*j + 1] -= b.fy[q]; f[3*j + 2] -= b.fz[q];
        torque[3*j] += b.tjx[q]; torque[3*j + 1] += b.tjy[q]; torque[3*j + 2] += b.tjz[q];
      }
    }
    return true;
  }

  // An unbonded or broken pair apart: the models' surfacesClose, which read of
  // the pair only its flags and history line (and no force results), unless
  // it would write what the pair already holds. The test inline (most pairs
  // apart are closed already), the models' close a call.
  inline __attribute__((always_inline)) void close_apart(int *flags, double *line)
  {
    if (!closed(flags, line)) surfaces_close(flags, line);
  }

  __attribute__((noinline)) void surfaces_close(int *flags, double *line)
  {
    sidata.contact_flags = flags;
    sidata.contact_history = line;
    cmodel.surfacesClose(sidata, i_forces, j_forces);
  }

  // An unbonded or broken pair apart that its models' surfacesClose already
  // closed: only the normal model's flag set, the shear spring zero and the
  // rolling moment +0. surfacesClose would write just that again (the
  // normal model sets its flag, cohesion, tangential and rolling clear
  // theirs, the tangential model zeroes a non-zero spring, the rolling model
  // writes +0 to the moment). On the values' bits: +0 is the one double whose
  // bits are all 0, and +-0 the ones whose bits past the sign are.
  inline __attribute__((always_inline)) bool closed(const int *flags, const double *line) const
  {
    if (!flags || *flags != CONTACT_NORMAL_MODEL || shear_offset < 0) return false;
    const uint64_t magnitude = ~(uint64_t(1) << 63);
    const double * const shear = &line[shear_offset];
    if (((bits(shear[0]) | bits(shear[1]) | bits(shear[2])) & magnitude) != 0) return false;
    if (!ROLLS) return true;
    const double * const moment = &line[rolling_moment_offset];
    return (bits(moment[0]) | bits(moment[1]) | bits(moment[2])) == 0;
  }

  static uint64_t bits(double v)
  {
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return b;
  }

  // An intact bond in contact, c's pair and normal given: the surface model's
  // kinematics (SurfaceModel<SURFACE_DEFAULT>::surfacesIntersect), the normal
  // model's force (NormalModel<HOOKE_STIFFNESS>::surfacesIntersect, plain), the
  // bond's step and its rolling (cohesion bond/linear), and the flags that the
  // models set on an intact bond: their operations, in their order, on their
  // values. false: the bond needs the models' path this step (c's flags are
  // untouched; the models set them).
  // DIM 2 (planar, cohesionModel.is_planar()): z of positions, velocities and
  // the normal, x and y of omega are +0 (fix enforce2d writes 0.0), and the
  // contact point lies inside both disks (cri, crj > 0), so the 3D lines
  // reduce to the ones below with the same result bit for bit, signed zeros
  // included (a + (+0) is kept where a may be -0; +0 - a is not -a at a = +0).
  template<int DIM>
  inline __attribute__((always_inline))
  bool intact_contact(IntactContact & c, const double *delta, double r, double rinv, double meff,
                      const double *vi, const double *vj, ForceData & fi, ForceData & fj)
  {
    const double * const wi = c.omega_i;
    const double * const wj = c.omega_j;
    const double enx = c.en[0], eny = c.en[1], enz = c.en[2];
    const double vr1 = vi[0] - vj[0];
    const double vr2 = vi[1] - vj[1];
    const double deltan = c.radsum - r;
    const double dx = delta[0], dy = delta[1], dz = delta[2];
    const double cri = c.radi - 0.5*deltan;
    const double crj = c.radj - 0.5*deltan;
    const double wr3 = (cri*wi[2] + crj*wj[2])*rinv;
    double vn;
    if (DIM == 2) {
      vn = vr1*enx + vr2*eny + 0.0;
      c.vt[0] = (vr1 - vn*enx) - (0.0 - dy*wr3);
      c.vt[1] = (vr2 - vn*eny) - dx*wr3;
      c.vt[2] = 0.0;
    } else {
      const double vr3 = vi[2] - vj[2];
      vn = vr1*enx + vr2*eny + vr3*enz;
      const double vt1 = vr1 - vn*enx;
      const double vt2 = vr2 - vn*eny;
      const double vt3 = vr3 - vn*enz;
      const double wr1 = (cri*wi[0] + crj*wj[0])*rinv;
      const double wr2 = (cri*wi[1] + crj*wj[1])*rinv;
      c.vt[0] = vt1 - (dz*wr2 - dy*wr3);
      c.vt[1] = vt2 - (dx*wr3 - dz*wr1);
      c.vt[2] = vt3 - (dy*wr1 - dx*wr2);
    }
    c.vn = vn;
    c.deltan = deltan;
    c.cri = cri;
    c.crj = crj;

    const BondedNormalModel::Coefficients & k = normal_coefficients[c.type_pair];
    const BondedNormalModel & normal = cmodel.normalModel;
    double gamman, gammat;
    if (normal.absolute()) {
      gamman = k.gamma_n;
      gammat = k.gamma_t;
    } else {
      gamman = meff*k.gamma_n;
      gammat = meff*k.gamma_t;
    }
    if (!normal.damps_tangentially()) gammat = 0.0;
    c.gamman = gamman;
    c.gammat = gammat;
    const double Fn_damping = -gamman*vn;
    const double Fn_contact = k.kn*deltan;
    const double Fn = Fn_damping + Fn_contact;
    fi.delta_F[0] += Fn*enx;
    fi.delta_F[1] += Fn*eny;
    fj.delta_F[0] += -fi.delta_F[0];
    fj.delta_F[1] += -fi.delta_F[1];
    if (DIM == 3) {  // in 2D both stay +0: +0 + Fn*(+0), +0 + -(+0)
      fi.delta_F[2] += Fn*enz;
      fj.delta_F[2] += -fi.delta_F[2];
    }

    const bool done = cmodel.cohesionModel.template intact_contact_step<DIM, ROLLS>(c, fi, fj);
    if (!done) return false;
    // the flags the models set on this contact, at once (nothing reads them in between)
    if (c.flags)
      *c.flags |= CONTACT_NORMAL_MODEL | CONTACT_COHESION_MODEL | CONTACT_TANGENTIAL_MODEL |
                  (ROLLS ? CONTACT_ROLLING_MODEL : 0);
    return true;
  }

  // An intact bond at a gap: the bond's step (cohesion bond/linear), the
  // models' flags on it, the forces added (to fi_sum, ti_sum: i's, fj_sum,
  // tj_sum: j's). false as intact_contact.
  template<int DIM>
  inline __attribute__((always_inline))
  bool intact_gap(const IntactPair & c, const double *delta, double rsq,
                  const double *vi, const double *vj, const double *rmass, double *fi_sum,
                  double *ti_sum, double *fj_sum, double *tj_sum, int j_added_below, int nlocal,
                  int newton_pair, PairGran * pg, bool tally)
  {
    const int i = c.i, j = c.j;
    ForceData fi, fj;
    const bool done = cmodel.cohesionModel.template intact_gap_step<DIM, ROLLS>(
        c, delta, rsq, vi, vj, rmass[i], rmass[j], fi, fj);
    if (!done) return false;
    if (c.flags)
      *c.flags |= CONTACT_NORMAL_MODEL | CONTACT_COHESION_MODEL | (ROLLS ? CONTACT_ROLLING_MODEL : 0);
    if (c.computeflag) {
      add<DIM>(fi_sum, ti_sum, fi);
      if (j < j_added_below) add<DIM>(fj_sum, tj_sum, fj);
    }
    if (tally)
      pg->ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fi.delta_F[0], fi.delta_F[1],
                       fi.delta_F[2], delta[0], delta[1], delta[2]);
    return true;
  }

  static inline void set_pair(IntactPair & c, int i, int j, int type_pair, double radi,
                              double radj, double radsum, double *history, int *flags,
                              bool computeflag, bool update_history, const double *wi,
                              const double *wj)
  {
    c.i = i; c.j = j; c.type_pair = type_pair;
    c.radi = radi; c.radj = radj; c.radsum = radsum;
    c.history = history;
    c.flags = flags;
    c.computeflag = computeflag;
    c.update_history = update_history;
    c.omega_i = wi;
    c.omega_j = wj;
  }

  // DIM 2, a planar lean path: x, y of the force and z of the torque. Its
  // other components are +0 (intact_contact, intact_gap), as is every other pair's there
  // (+0 + a product with a zero component is +0), and so are the sums they go
  // to, from force_clear's +0 on: adding them would change no bit.
  template<int DIM>
  static inline void add(double * const fi, double * const ti, const ForceData & forces)
  {
    fi[0] += forces.delta_F[0];
    fi[1] += forces.delta_F[1];
    if (DIM == 3) {
      fi[2] += forces.delta_F[2];
      ti[0] += forces.delta_torque[0];
      ti[1] += forces.delta_torque[1];
    }
    ti[2] += forces.delta_torque[2];
  }

  // A bond kernel's forces (intact_bond_step): on i, and on j unless j's
  // force is not added here. DIM 2: x, y of the force and z of the torques,
  // as add.
  template<int DIM>
  static inline void add_bond(double * const fi, double * const ti, double * const fj,
                              double * const tj, bool add_j, const SlakingBond::PairForces & b)
  {
    const int first_torque = DIM == 2 ? 2 : 0;
    for (int c = 0; c < DIM; c++) fi[c] += b.force[c];
    for (int c = first_torque; c < 3; c++) ti[c] += b.torque_i[c];
    if (!add_j) return;
    for (int c = 0; c < DIM; c++) fj[c] -= b.force[c];
    for (int c = first_torque; c < 3; c++) tj[c] += b.torque_j[c];
  }

  // What stock's loop does per pair that this one leaves out: a run that
  // needs it is stopped here, once per pass, never run without it.
  void require_supported(PairGran * pg)
  {
    const char *what = NULL;
    if (pg->storeSumDelta()) what = "multicontact radii (fix multicontact/halfspace)";
    else if (pg->storeContactForces()) what = "stored contact forces (multisphere or fix contactproperty)";
    else if (pg->storeContactForcesStress()) what = "stored contact forces for stress";
    else if (pg->store_sum_normal_force()) what = "the summed normal force (sum_normal_force_)";
    else if (modify->n_fixes_style("insert/stream/predefined")) what = "fix insert/stream/predefined";
    else if (atom->shapetype_flag || !atom->sphere_flag) what = "non-spherical particles";
    if (!what) return;
    const std::string msg = std::string("pair_style gran, pair_loop ") +
        (bitwise ? "bitwise: " : "bonded: ") + what +
        " is not supported by this loop; add 'pair_loop stock' to the pair_style";
    error->all(FLERR, msg.c_str());
  }
};

// What the factory creates: the path chosen by pair_loop, built in settings()
// or read_restart_settings(), and forwarded to.
template<int ROLLING>
class PairGranBondedPath : private Pointers, public IGranularPairStyle {
  typedef typename BondedStyle<ROLLING>::Style Style;
  typedef PairStyles::Granular<ContactModel<Style> > StockLoop;

  PairGran * parent;
  IGranularPairStyle * path;

public:
  PairGranBondedPath(LAMMPS * lmp, PairGran * parent, int64_t) :
    Pointers(lmp), parent(parent), path(NULL) {}
  ~PairGranBondedPath() { delete path; }

  enum Loop { LOOP_BONDED, LOOP_WALK, LOOP_BITWISE, LOOP_STOCK };

  // pair_loop bonded|walk|bitwise|stock, taken out before the models' settings see the arguments
  void settings(int nargs, char ** args, IContactHistorySetup * hsetup)
  {
    Loop loop = LOOP_BONDED;
    int kept = 0;
    for (int a = 0; a < nargs; a++) {
      if (strcmp(args[a], "pair_loop") != 0) {
        args[kept++] = args[a];
        continue;
      }
      if (a + 1 >= nargs)
        error->all(FLERR, "pair_style gran: keyword 'pair_loop' needs a value: 'bonded' "
                   "(the default), 'walk', 'bitwise' or 'stock'");
      const char * const value = args[++a];
      if (strcmp(value, "stock") == 0) loop = LOOP_STOCK;
      else if (strcmp(value, "bitwise") == 0) loop = LOOP_BITWISE;
      else if (strcmp(value, "walk") == 0) loop = LOOP_WALK;
      else if (strcmp(value, "bonded") != 0) {
        const std::string msg = std::string("pair_style gran: pair_loop = '") + value +
            "', but it must be 'bonded' (the default), 'walk' (the bonded loop without its bond "
            "index), 'bitwise' (the bonded loop in stock's arithmetic) or 'stock' (LIGGGHTS' own loop)";
        error->all(FLERR, msg.c_str());
      }
    }
    create(loop);
    path->settings(kept, args, hsetup);
  }

  // a restart names only the models: the default path
  void read_restart_settings(FILE * fp, int64_t hash)
  {
    create(LOOP_BONDED);
    path->read_restart_settings(fp, hash);
  }

  void init_granular() { path->init_granular(); }
  void write_restart_settings(FILE * fp) { path->write_restart_settings(fp); }
  void compute_force(PairGran * pg, int eflag, int vflag, int addflag)
  { path->compute_force(pg, eflag, vflag, addflag); }
  int get_history_offset(const std::string hname) { return path->get_history_offset(hname); }
  double stressStrainExponent() { return path->stressStrainExponent(); }
  int64_t hashcode() { return Style::HASHCODE; }
  bool contact_match(const std::string mtype, const std::string model)
  { return path->contact_match(mtype, model); }

private:
  void create(Loop loop)
  {
    if (loop == LOOP_STOCK) path = new StockLoop(lmp, parent, Style::HASHCODE);
    else path = new BondedPairLoop<ROLLING>(lmp, parent, loop == LOOP_BITWISE, loop == LOOP_BONDED);
    if (comm->me != 0) return;
    const char * const msg =
        loop == LOOP_STOCK ? "pair_style gran: pair_loop stock (LIGGGHTS' own pair loop)\n"
      : loop == LOOP_BITWISE ? "pair_style gran: pair_loop bitwise (the bonded pair loop in "
                               "stock's arithmetic)\n"
      : loop == LOOP_WALK ? "pair_style gran: pair_loop walk (the bonded pair loop without its "
                            "bond index)\n"
      : "pair_style gran: pair_loop bonded (the bonded pair loop)\n";
    if (screen) fputs(msg, screen);
    if (logfile) fputs(msg, logfile);
  }
};

}
}

#endif // PAIR_GRAN_BONDED_H_
