#!/bin/bash
# A study on a Dask cluster under Slurm: a scheduler on the first node, one
# Dask worker per node with one thread per core (each thread runs one case,
# `sph run ... --threads 1`), and the study itself on the first node.
#
# Submit from the repository root, on a filesystem that every node mounts at
# the same path (the built sph, the specs and results/ live there):
#
#   sbatch studies/slurm/dask_study.sbatch stability --spec rising_bubble
#   sbatch --nodes=8 studies/slurm/dask_study.sbatch convergence --out results/convergence
#
# The arguments are those of `python3 -m studies`; --scheduler is added. When
# the job ends before the study (time limit), submit it again: finished cases
# are kept and the others resume from their last checkpoint (see
# docs/studies.md, "Running on a Dask cluster").
#SBATCH --job-name=sph2phase-study
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=12:00:00
#SBATCH --output=%x-%j.log

set -uo pipefail
REPO=${SLURM_SUBMIT_DIR:?submit this script with sbatch from the repository root}
cd "$REPO" || exit 2
export PYTHONPATH="$REPO"  # the workers import studies.runner from the shared checkout
PYTHON=/usr/bin/python3
SCHEDULER_FILE="$REPO/results/dask-scheduler-$SLURM_JOB_ID.json"
mkdir -p results

# The scheduler writes its address to a file on the shared filesystem; workers
# and the study read it there, so no host or port is chosen by hand.
dask scheduler --scheduler-file "$SCHEDULER_FILE" --no-dashboard &
scheduler=$!
for _ in $(seq 120); do [ -s "$SCHEDULER_FILE" ] && break; sleep 1; done
[ -s "$SCHEDULER_FILE" ] || { echo "the Dask scheduler did not start" >&2; kill $scheduler; exit 1; }

srun --ntasks="$SLURM_NNODES" --ntasks-per-node=1 --cpus-per-task="$SLURM_CPUS_PER_TASK" \
  dask worker --scheduler-file "$SCHEDULER_FILE" --nthreads "$SLURM_CPUS_PER_TASK" \
    --memory-limit 0 --no-dashboard --local-directory "${TMPDIR:-/tmp}" --death-timeout 120 &
workers=$!

status=0
"$PYTHON" -m studies "$@" --scheduler "$SCHEDULER_FILE" || status=$?

kill $workers $scheduler 2>/dev/null
wait
rm -f "$SCHEDULER_FILE"
exit $status
