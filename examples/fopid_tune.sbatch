#!/bin/bash
# A tuning job on a Slurm cluster: 4 nodes, one MPI rank a node, every core of a node as that
# rank's OpenMP threads. Submit with `sbatch examples/fopid_tune.sbatch`; stop it cleanly with
# `scancel --signal=USR1 --batch JOBID` (rank 0 stops after its batch and writes the interrupted
# result), resume by submitting it again (the checkpoint is read if it exists).
#
# What keeps the result reproducible: the same fopid_tune version on every node (one build on a
# shared file system), the same flags on every rank (they are: mpirun gives each the same command
# line), the input files (--scenario FILE, --robot, --initial) readable on every node, and the
# seed fixed. The number of nodes, ranks and threads does not change the result bytes (only
# "command", "threads", "ranks" and "wall_seconds"), and a checkpoint written on 4 nodes resumes
# on any other count.
#SBATCH --job-name=fopid-tune
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=02:00:00
#SBATCH --output=fopid-tune-%j.log
set -euo pipefail

result=results/cluster.json
checkpoint=results/cluster.ckpt
resume=()
if [ -f "$checkpoint" ]; then resume=(--resume "$checkpoint"); fi
mkdir -p results

# -q: no banners of mpirun's own, so a failure is the program's one line. --bind-to none lets a
# rank's OpenMP threads use every core Slurm gave it.
mpirun -q --bind-to none -np "$SLURM_NTASKS" \
  fopid_tune tune --scenario all --budget 20000 --seed 1 --optimizer ea \
  --threads "$SLURM_CPUS_PER_TASK" --rank-timeout 300 \
  --checkpoint "$checkpoint" "${resume[@]}" --out "$result" --quiet
