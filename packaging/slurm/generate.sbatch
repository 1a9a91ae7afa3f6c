#!/bin/bash
# One part of a sharded `wildocc generate` per array task. Submit it with
# submit-generate.sh, which asks `--plan` for the memory a part needs:
#   packaging/slurm/submit-generate.sh INPUT OUT PARTS [generate flags...]
# or by hand, with a contiguous array of PARTS tasks:
#   sbatch --array=0-$((PARTS-1)) --mem=2G packaging/slurm/generate.sbatch INPUT --out OUT [flags...]
# Each task does part SLURM_ARRAY_TASK_ID of SLURM_ARRAY_TASK_COUNT on
# SLURM_CPUS_PER_TASK threads, resumes what an earlier try left, and records
# itself in OUT/parts/. When all are done: wildocc generate --merge OUT.
#SBATCH --job-name=wildocc-generate
#SBATCH --cpus-per-task=2
#SBATCH --output=wildocc-generate-%A_%a.out
set -euo pipefail
# Jobs inherit the submitter's PATH; WILDOCC names another build.
exec "${WILDOCC:-wildocc}" generate "$@" --quiet
