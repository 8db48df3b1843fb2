/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    cohesion bond/linear's step on a bonded pair (cohesion_model_bond_linear.h
    declares the class). In a unit of its own, so that an edit here rebuilds
    this file alone, not lammps.cpp, the unit of every contact law.
------------------------------------------------------------------------- */

#include "contact_models.h"
#include "cohesion_model_bond_linear.h"
#include "timestep_stability_kernel.h"

namespace LIGGGHTS {
namespace ContactModels {

// The normal model has applied kn*overlap - gamman*vn with this pair's
// sidata.gammat-style damping: the bond adds its reference pre-load, its
// shear spring and the tangential damping. DIM 2: a planar pair (see planar).
template<int DIM>
void CohesionModel<COHESION_BOND_LINEAR>::bonded_intersect(SurfacesIntersectData & sidata,
                                                          ForceData & i_forces, ForceData & j_forces)
{
  double * const hist = &sidata.contact_history[history_offset];
  double * const shear = &sidata.contact_history[shear_offset];
  const bool update_history = sidata.computeflag && sidata.shearupdate;
  if (hist[SlakingBond::SLOT_STATE] == SlakingBond::BOND_NONE) form_bond(sidata, hist, 0.);

  const TypePair &t = type_pair(sidata.itype, sidata.jtype);
  SlakingBond::BondParams wet;
  const double theta = softening ? soften(t, sidata.i, sidata.j, hist, wet) : 0.;
  const SlakingBond::BondParams &bond = softening ? wet : t.bond;
  SlakingBond::BondKinematics k;
  k.overlap = sidata.deltan;
  k.vn = sidata.vn;
  k.vt[0] = sidata.vtr1; k.vt[1] = sidata.vtr2; k.vt[2] = sidata.vtr3;
  k.en[0] = sidata.en[0]; k.en[1] = sidata.en[1]; k.en[2] = sidata.en[2];
  k.gamma_n = sidata.gamman;
  k.gamma_t = sidata.gammat;
  k.dt = update_history ? update->dt : 0.;
  const SlakingBond::BondMemory m = memory(hist, shear);
  const SlakingBond::BondStepResult r = SlakingBond::bond_step<DIM>(bond, m, k);
  if (!update_history || radii_can_change) check_reach(sidata, hist, t, 0.);

  // a gap bond is stress-free at its reference: add the pre-load difference
  const double fn_reference = -t.bond.kn*m.ref_overlap;
  sidata.Fn += fn_reference;
  if (r.state != SlakingBond::BOND_INTACT) {
    // a shear break in compression (a tension break needs a gap): Fn
    // stays, and the stock spring (these slots) goes on from the capped
    // one; stock tangential history adds this step's increment next
    if (update_history) {
      for (int c = 0; c < 3; c++) shear[c] = r.shear[c] - k.vt[c]*update->dt;
      record_break(sidata, hist, r.state, theta);
    }
    apply<DIM>(sidata.en, fn_reference, 0., 0., 0., sidata.cri, sidata.crj, i_forces, j_forces);
    return;
  }
  if (sidata.computeflag) check_step(sidata, -k.overlap, k.vn);
  if (update_history)
    for (int c = 0; c < 3; c++) shear[c] = r.shear[c];
  hist[SlakingBond::SLOT_NORMAL_FORCE] = r.fn_elastic;
  if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_COHESION_MODEL;
  apply<DIM>(sidata.en, fn_reference, r.ft[0], r.ft[1], r.ft[2], sidata.cri, sidata.crj, i_forces,
             j_forces);
  if (rolling.active())
    roll(sidata, sidata.en, r.fn_elastic, hist, sidata.omega_i, sidata.omega_j, i_forces, j_forces);
}

// an intact bond at a gap, or an unbonded pair while form_bonds runs:
// the bond is the only force, normal and tangential, elastic and viscous
template<int DIM>
void CohesionModel<COHESION_BOND_LINEAR>::bonded_close(SurfacesCloseData & scdata,
                                                      ForceData & i_forces, ForceData & j_forces)
{
  double * const hist = &scdata.contact_history[history_offset];
  double * const shear = &scdata.contact_history[shear_offset];
  const double r_dist = std::sqrt(scdata.rsq);
  const double overlap = scdata.radsum - r_dist;

  if (hist[SlakingBond::SLOT_STATE] == SlakingBond::BOND_NONE) {
    if (-overlap > gap_tolerance) return;
    form_bond(scdata, hist, overlap);
  }

  const bool update_history = scdata.computeflag && scdata.shearupdate;
  const int i = scdata.i, j = scdata.j;
  const TypePair &t = type_pair(scdata.itype, scdata.jtype);
  SlakingBond::BondParams wet;
  const double theta = softening ? soften(t, i, j, hist, wet) : 0.;
  const SlakingBond::BondParams &bond = softening ? wet : t.bond;
  SlakingBond::BondKinematics k;
  const double * const wi = atom->omega[i];
  const double * const wj = atom->omega[j];
  double cri, crj;
  SlakingBond::pair_kinematics<DIM>(scdata.delta, r_dist, overlap, scdata.radi, scdata.radj,
                                    atom->v[i], atom->v[j], wi, wj, k, cri, crj);

  // viscous damping as the normal and tangential models apply it in contact
  const double mi = atom->rmass[i], mj = atom->rmass[j];
  const double damping_mass = absolute_damping ? 1. : SlakingDEM::reduced_mass(mi, mj);
  k.gamma_n = damping_mass*t.gamma_n;
  k.gamma_t = damping_mass*t.gamma_t;
  k.dt = update_history ? update->dt : 0.;

  const SlakingBond::BondStepResult r = SlakingBond::bond_step<DIM>(bond, memory(hist, shear), k);
  if (!update_history || radii_can_change) check_reach(scdata, hist, t, -overlap);
  if (r.state != SlakingBond::BOND_INTACT) {
    // any break at a gap: no force from now on
    if (update_history) {
      record_break(scdata, hist, r.state, theta);
      shear[0] = shear[1] = shear[2] = 0.;
      if (scdata.contact_flags) *scdata.contact_flags &= ~CONTACT_COHESION_MODEL;
    }
    return;
  }
  if (scdata.computeflag) check_step(scdata, -overlap, k.vn);
  if (update_history)
    for (int c = 0; c < 3; c++) shear[c] = r.shear[c];
  hist[SlakingBond::SLOT_NORMAL_FORCE] = r.fn_elastic;

  apply<DIM>(k.en, r.fn_elastic + r.fn_damping, r.ft[0], r.ft[1], r.ft[2], cri, crj, i_forces,
             j_forces);
  if (rolling.active()) roll(scdata, k.en, r.fn_elastic, hist, wi, wj, i_forces, j_forces);
  scdata.has_force_update = true;
  if (scdata.contact_flags) *scdata.contact_flags |= CONTACT_COHESION_MODEL;
}

template void CohesionModel<COHESION_BOND_LINEAR>::bonded_intersect<2>(
    SurfacesIntersectData &, ForceData &, ForceData &);
template void CohesionModel<COHESION_BOND_LINEAR>::bonded_intersect<3>(
    SurfacesIntersectData &, ForceData &, ForceData &);
template void CohesionModel<COHESION_BOND_LINEAR>::bonded_close<2>(
    SurfacesCloseData &, ForceData &, ForceData &);
template void CohesionModel<COHESION_BOND_LINEAR>::bonded_close<3>(
    SurfacesCloseData &, ForceData &, ForceData &);

}
}
