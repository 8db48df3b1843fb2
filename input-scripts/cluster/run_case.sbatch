#!/bin/bash
# SLURM template for a long LIGGGHTS case run that survives wall-time limits.
#
#   cd input-scripts/compression2d            # the case folder, with its inputs ready
#   sbatch --export=ALL,CASE_SCRIPT=in.compression2d,CASE_VARS="-var t_mu 500 -var py 16 -var px 1" \
#          ../cluster/run_case.sbatch
#
# Each job: exits at once if the run is finished (final.restart exists); otherwise
# queues its own successor (afterany: it starts when this job ends for any reason,
# including the wall-time kill), then starts LIGGGHTS fresh or resumes it from the
# newer of the two alternating checkpoints ckpt.0.restart / ckpt.1.restart. Every run
# gets its own run_tag (run_tag.count), so its output files sit beside the earlier ones.
# The case script must support -var start fresh|resume, -var restart_file F and
# -var run_tag N, and run through ../common/run_with_checkpoints.in (in.compression2d
# and in.slaking2d do).
#
#SBATCH --job-name=slaking-case
#SBATCH --nodes=1
#SBATCH --ntasks=16
#SBATCH --time=12:00:00
#SBATCH --output=slurm-%j.out
set -euo pipefail

CASE_SCRIPT=${CASE_SCRIPT:?set CASE_SCRIPT, e.g. in.compression2d}
CASE_VARS=${CASE_VARS:-}
LIGGGHTS=${LIGGGHTS:-$SLURM_SUBMIT_DIR/../../build/liggghts}
MAX_CHAIN=${MAX_CHAIN:-20}          # successor jobs at most: stops a run that never ends
CHAIN=${CHAIN:-0}
cd "$SLURM_SUBMIT_DIR"

if [ -e final.restart ]; then
  echo "run_case.sbatch: final.restart exists, the run is complete"
  exit 0
fi

if [ "$CHAIN" -lt "$MAX_CHAIN" ]; then
  sbatch --dependency=afterany:"$SLURM_JOB_ID" \
         --export=ALL,CHAIN=$((CHAIN + 1)),CASE_SCRIPT="$CASE_SCRIPT",CASE_VARS="$CASE_VARS" \
         "$0" || echo "run_case.sbatch: could not queue a successor"
fi

# run_tag counts this folder's runs: each run writes its own output files
run_tag=$(( $(cat run_tag.count 2>/dev/null || echo -1) + 1 ))
echo "$run_tag" > run_tag.count

run_liggghts() {  # run_liggghts START_ARGS... ; the log name carries the job id
  # shellcheck disable=SC2086  # CASE_VARS is a list of words on purpose
  mpirun -np "$SLURM_NTASKS" "$LIGGGHTS" -in "$CASE_SCRIPT" "$@" -var run_tag "$run_tag" \
    $CASE_VARS -log "log.${SLURM_JOB_ID}.liggghts"
}

# checkpoints are complete by construction (written under a temporary name, then
# renamed: ../common/run_with_checkpoints.in); a ckpt.partial.restart left by a kill
# mid-write is ignored
newest=$(ls -t ckpt.0.restart ckpt.1.restart 2>/dev/null | head -n 1 || true)
if [ -z "$newest" ]; then
  run_liggghts -var start fresh
else
  echo "run_case.sbatch: resuming from $newest as run_tag $run_tag"
  run_liggghts -var start resume -var restart_file "$newest"
fi
