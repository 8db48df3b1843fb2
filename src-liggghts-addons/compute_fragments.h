/* ----------------------------------------------------------------------
    Slaking DEM add-ons for LIGGGHTS 3.8.0, distributed under the terms of
    the GNU Public License, version 2 or later.

    compute fragments: the connected components of the intact bonds of
    cohesion bond/linear, per atom and as global size statistics.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS

ComputeStyle(fragments,ComputeFragments)

#else

#ifndef LMP_COMPUTE_FRAGMENTS_H
#define LMP_COMPUTE_FRAGMENTS_H

#include "compute.h"
#include <vector>

namespace LAMMPS_NS {

class ComputeFragments : public Compute {
 public:
  ComputeFragments(class LAMMPS *, int &iarg, int, char **);
  ~ComputeFragments();
  void init();
  void compute_vector();
  void compute_peratom();
  int pack_comm(int, int *, double *, int, int *);
  void unpack_comm(int, int, double *);
  int pack_reverse_comm(int, int, double *);
  void unpack_reverse_comm(int, int *, double *);
  double memory_usage();

 private:
  class PairGran *pair;
  int state_offset;
  std::vector<double> class_edges;  // equivalent-diameter edges of the size classes
  std::vector<double> label;        // fragment ID of every local and ghost atom
  int nmax;
  double **fragment_atom;           // per atom: fragment ID, its equivalent diameter
  double atoms_before;

  void label_fragments();
  void intact_bond_edges(std::vector<std::pair<int, int> > &edges);
  void report_losses(double atoms_now);
};

}

#endif
#endif
