#!/bin/bash
# The full study as a Slurm job array: 14 shards of the 140 runs (10 runs each), every task
# writing into one shared results folder (the shard comes from SLURM_ARRAY_TASK_*; each task
# prints which shard it is and which runs it owns). Then the report, once every task is done:
#   jobid=$(sbatch --parsable docs/examples/study.slurm)
#   sbatch --dependency=afterok:$jobid --wrap "./target/release/gaswalk report $HOME/gaswalk-results"
#
# Build portably for a cluster whose nodes differ (results are identical either way):
#   RUSTFLAGS="-C target-cpu=x86-64-v2" cargo build --release
# (the repository's .cargo/config.toml builds with target-cpu=native, whose binary may fail
# with "illegal instruction" on older nodes.) With several tasks per node, give each its
# cores: RAYON_NUM_THREADS below follows --cpus-per-task, and srun is given it explicitly
# (from Slurm 22.05 srun no longer inherits --cpus-per-task from sbatch).
#SBATCH --job-name=gaswalk
#SBATCH --array=1-14
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=gaswalk-%A_%a.log
set -euo pipefail
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-2}"
srun -c "$SLURM_CPUS_PER_TASK" ./target/release/gaswalk study --out "$HOME/gaswalk-results"
