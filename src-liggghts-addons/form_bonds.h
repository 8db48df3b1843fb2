/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    form_bonds: bonds the contacts that exist now (cohesion bond/linear).
------------------------------------------------------------------------- */

#ifdef COMMAND_CLASS

CommandStyle(form_bonds,FormBonds)

#else

#ifndef LMP_FORM_BONDS_H
#define LMP_FORM_BONDS_H

#include "pointers.h"

namespace LAMMPS_NS {

class FormBonds : protected Pointers {
 public:
  FormBonds(class LAMMPS *lmp) : Pointers(lmp), fix_events(NULL) {}
  void command(int, char **);

 private:
  class FixPropertyAtom *fix_events;  // bondEvents: what the contact model counted
  double count_events(int column);
};

}

#endif
#endif
