#!/usr/bin/env bash
# A dmp ensemble across the nodes of a Slurm allocation (see the README,
# "Beyond one machine"). Submit from the repository's root:
#
#   sbatch examples/slurm/ensemble.sbatch scenes/sorter_case1.dmp
#
# Rank 0 hands out the runs and is the only writer of OUT; every rank runs
# `--jobs` simulations at once. OUT must be on a filesystem every node sees
# (the scene too). Resubmit with RESUME=1 after a failure or a timeout:
# `--resume` continues from OUT/runs.jsonl on any number of ranks, to the
# same result.
#
#SBATCH --job-name=dmp-ensemble
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --output=dmp-ensemble-%j.log

set -euo pipefail
scene=${1:?usage: sbatch examples/slurm/ensemble.sbatch SCENE.dmp [OUT]}
out=${2:-out/slurm/$(basename "$scene" .dmp)}

# dmp built with the MPI transport, against the cluster's MPI (load its
# module first if it has one, e.g. `module load openmpi`):
#   cargo build --release --features mpi
dmp=${DMP:-target/release/dmp}

resume=()
[ "${RESUME:-0}" = 1 ] && resume=(--resume)

# One rank per node, one simulation per core. `srun` starts the ranks
# through Slurm's PMI; with OpenMPI's own launcher this line is
#   mpirun -np "$SLURM_NTASKS" "$dmp" ensemble ...
srun --cpu-bind=none "$dmp" ensemble "$scene" \
  --out "$out" --jobs "${SLURM_CPUS_PER_TASK:-1}" --quiet "${resume[@]}"

echo "results in $out (results.md, results.json, network.json, runs.jsonl, timing.json)"
