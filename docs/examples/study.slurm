```bash
#!/bin/bash
#SBATCH --job-name=gaswalk
#SBATCH --array=1-14          # 14 shards of the 140 runs: 10 runs each
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
#SBATCH --output=gaswalk-%A_%a.log
# Every task writes into the same shared results folder; the shard comes from SLURM_ARRAY_*.
srun ./target/release/gaswalk study --out "$HOME/gaswalk-results"
