/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    tangential bond/history: the tangential part of the linear contact bond,
      pair_style gran model hooke/stiffness tangential bond/history cohesion bond/linear

    A contact that is not an intact bond of cohesion bond/linear (never
    bonded, broken, or a wall) gets stock tangential history: the incremental
    shear spring capped at mu*|Fn|, viscous damping below the cap. This class
    derives from the stock model and calls it, so that part is the stock code
    itself. An intact bond gets nothing here: cohesion bond/linear (called
    just before this model) applies its elastic shear force (the bond's own
    spring) and its tangential viscous damping -gammat*vt in one go. That is
    the force the bond law has on stock tangential history, whose spring
    cohesion bond/linear holds at zero so that it adds only the damping, but
    without running the stock spring, its rotation and its Coulomb cap for
    nothing.

    The bond state is read after cohesion bond/linear has updated it this
    step: a bond that broke in shear now is already a frictional contact
    (its capped spring was handed to the stock slots).

    Docs: docs/tangential_bond_history.txt.
------------------------------------------------------------------------- */

#ifdef TANGENTIAL_MODEL
TANGENTIAL_MODEL(TANGENTIAL_BOND_HISTORY,bond/history,21)
#else

#ifndef TANGENTIAL_MODEL_BOND_HISTORY_H_
#define TANGENTIAL_MODEL_BOND_HISTORY_H_

#include "contact_models.h"
#include "tangential_model_history.h"
#include "error.h"
#include "bond_envelope_kernel.h"

namespace LIGGGHTS {
namespace ContactModels {

  template<>
  class TangentialModel<TANGENTIAL_BOND_HISTORY> : public TangentialModel<TANGENTIAL_HISTORY> {
    typedef TangentialModel<TANGENTIAL_HISTORY> StockHistory;

  public:
    TangentialModel(LAMMPS * lmp, IContactHistorySetup * hsetup, class ContactModelBase * c) :
      StockHistory(lmp, hsetup, c), bond_state_offset(-1)
    {}

    void postSettings(IContactHistorySetup * hsetup, ContactModelBase * c)
    {
      // cohesion bond/linear registers it in its constructor (it is built first)
      bond_state_offset = c->get_history_offset("bond_state");
      if (bond_state_offset < 0)
        error->all(FLERR, "tangential bond/history works only with cohesion bond/linear; "
                   "without bonds write 'tangential history' (the same friction)");
      // the stock energy bookkeeping would miss the bond's own spring
      if (heating || elasticpotflag_ || dissipatedflag_)
        error->all(FLERR, "tangential bond/history: heating_tangential_history, "
                   "computeElasticPotential and computeDissipatedEnergy are not supported "
                   "(bonded contacts store their shear energy in cohesion bond/linear); "
                   "set them off");
      StockHistory::postSettings(hsetup, c);
    }

    void surfacesIntersect(const SurfacesIntersectData & sidata, ForceData & i_forces, ForceData & j_forces)
    {
      if (sidata.contact_history[bond_state_offset] != SlakingBond::BOND_INTACT) {
        StockHistory::surfacesIntersect(sidata, i_forces, j_forces);
        return;
      }
      // intact bond: its shear force and damping are cohesion bond/linear's
      if (sidata.contact_flags) *sidata.contact_flags |= CONTACT_TANGENTIAL_MODEL;
    }

  private:
    int bond_state_offset;
  };

}
}

#endif // TANGENTIAL_MODEL_BOND_HISTORY_H_
#endif
