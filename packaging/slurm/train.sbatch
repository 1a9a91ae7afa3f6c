#!/bin/bash
# OFFOcc training on several processes (one per Slurm task), the gradients
# averaged over Gloo; only rank 0 validates and writes the checkpoint:
#   sbatch --nodes=2 --ntasks-per-node=1 --cpus-per-task=16 packaging/slurm/train.sbatch \
#       --config paper --train Rellis-3D@pt_train.lst:generated --val Rellis-3D@pt_val.lst:generated --out ckpt
# N tasks of --batch B step like one process of batch N*B. Each rank prints
# "rank R of N parameter checksum X" at the end: the Xs match.
#SBATCH --job-name=wildocc-train
#SBATCH --ntasks=2
#SBATCH --cpus-per-task=2
#SBATCH --output=wildocc-train-%j.out
set -euo pipefail
# Rank 0 runs on the job's first node; it serves the rendezvous there.
MASTER_ADDR="${MASTER_ADDR:-$(scontrol show hostnames "$SLURM_JOB_NODELIST" | head -n 1)}"
MASTER_PORT="${MASTER_PORT:-$((20000 + SLURM_JOB_ID % 40000))}"
export MASTER_ADDR MASTER_PORT
# A rank that fails takes the others down at once instead of leaving them waiting.
srun --kill-on-bad-exit=1 "${WILDOCC:-wildocc}" train "$@"
