#!/usr/bin/env bash
# A Slurm batch script for distributed reverse scoring with hpn-mpi (README, "Running on
# a cluster"). Submit from the folder that holds the inputs:
#   sbatch scripts/slurm_score.sbatch test.h5 f.json g.json score.json
# One rank per node and its cores as threads here; for one rank per core instead, set
# --ntasks-per-node to the cores and --cpus-per-task=1.
#SBATCH --job-name=hpn-score
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --mem=64G
#SBATCH --time=02:00:00
#SBATCH --output=hpn-score-%j.log
set -euo pipefail

data="${1:?usage: sbatch slurm_score.sbatch DATA DYNAMICS HABITS OUT}"
dynamics="${2:?}"
habits="${3:?}"
out="${4:?}"

# Each rank's threads: the cores Slurm gave its task (hpn-mpi's default is one).
export HPN_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"

# srun starts the ranks (Open MPI's PMIx support); `mpiexec -n "$SLURM_NTASKS"` works too.
# --max-memory bounds the chunk of --data each rank reads at a time; every rank holds
# the test set's transitions (the candidate pools), which the report gives as pool_bytes.
srun hpn-mpi score --data "$data" --dynamics "$dynamics" --habits "$habits" \
  --trials 100000 --seeds 0,1,2 --max-memory 4G --quiet --out "$out"
