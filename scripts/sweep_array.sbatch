#!/bin/bash
# A regime map over a Slurm job array (docs/sweeps.md, "Resume, shards"): each array task runs
# one shard of the grid into the shared DIR; the task that finishes last writes sweep.csv, and
# running the same command again without --shard (e.g. after a failed task) assembles it.
#
#   sbatch scripts/sweep_array.sbatch                      # 8 tasks of 2 cores
#   sbatch --array=0-3 scripts/sweep_array.sbatch CASE DIR # other case / folder, 4 tasks
#   VARY="--vary w0=1e-5:1e-3:8:log" sbatch scripts/sweep_array.sbatch   # another grid
#
# afmshell reads the shard from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT (no --shard needed).
#SBATCH --job-name=afmshell-sweep
#SBATCH --array=0-7
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
#SBATCH --output=sweep-%A_%a.log
set -euo pipefail
CASE=${1:-cases/definity_fig7.toml}
DIR=${2:-sweep_map}
AFMSHELL=${AFMSHELL:-build/afmshell}
# the grid: VARY="--vary KEY=... --vary KEY=..." overrides the 30 x 30 map
VARY=${VARY:---vary kb_hat=1e-6:1e-3:30:log --vary PA_hat=0.01:10:30:log}
# shellcheck disable=SC2086
"$AFMSHELL" sweep "$CASE" $VARY --threads "${SLURM_CPUS_PER_TASK:-2}" --out "$DIR"
