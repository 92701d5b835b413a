#!/bin/bash
# SPDX-License-Identifier: MIT
# A sweep on a Slurm cluster (docs/sweep.md "On a cluster"): a job array with one task per run
# of the table; each task is `sweep run` with the index from SLURM_ARRAY_TASK_ID, so a task
# that is requeued or resubmitted continues its run from its checkpoint, a finished run is
# not recomputed, and two tasks of one index never run it at once (the run's lock). OUT must
# be on a file system every node sees.
#
#   sweep validate --table TABLE --base BASE                       # first: every row's scenario
#   ARRAY=$(sweep list --table TABLE --base BASE | tail -n +2 | cut -d, -f1 | paste -sd, -)
#   HFDEM_SWEEP=$PWD/build/examples/sweep sbatch --array="$ARRAY" tools/sweep.sbatch TABLE BASE OUT [sweep run options] [-- hydraulic_fracture options]
#   sweep status --out OUT; sweep collect --out OUT               # progress; results when done
#
# (for SPEC's table 7-2 ARRAY is 1-69). HFDEM_SWEEP is the sweep executable (default: `sweep`
# on PATH); hydraulic_fracture is taken from next to it unless --hydraulic-fracture is given.
# Each task uses --cpus-per-task OpenMP threads.
#SBATCH --job-name=hfdem-sweep
#SBATCH --cpus-per-task=1
#SBATCH --time=12:00:00
#SBATCH --requeue
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: sbatch --array=INDICES tools/sweep.sbatch TABLE BASE OUT [sweep run options] [-- hydraulic_fracture options]" >&2
  exit 2
fi
: "${SLURM_ARRAY_TASK_ID:?run this as a job array: sbatch --array=INDICES ...}"
table=$1 base=$2 out=$3
shift 3
export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_WAIT_POLICY=passive
exec "${HFDEM_SWEEP:-sweep}" run --table "$table" --base "$base" --out "$out" "$@"
