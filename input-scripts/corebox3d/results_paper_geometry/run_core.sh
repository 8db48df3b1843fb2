#!/bin/bash
# paper geometry D 50 x L 320 mm, d_mean 4 mm (11,151 spheres), S = 20, coarse-grained parameters
cd /tmp/lab2/core
STOP=${STOP:-0}
TAG=${TAG:-0}
exec nice -n 10 /work/wt-lab2/build/liggghts -in in.corebox3d -echo none -log log.$TAG \
  -var core_radius 0.025 -var core_length 0.32 -var d_mean 4e-3 -var speedup 20 \
  -var bond_gap_tolerance 2e-4 -var dt 4e-7 \
  -var kn 2e7 -var kt 5e6 -var t_mu 400 -var c_mu 200 \
  -var thermo_every ${THERMO:-10000} -var output_every ${OUTPUT:-1000} \
  -var stop_step $STOP -var run_tag $TAG -var snapshot_dt ${SNAP:-0.25} -var checkpoint_every ${CKPT:-1000000}
