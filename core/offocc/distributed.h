#pragma once
// Multi-process OFFOcc training on c10d's Gloo backend (LibTorch ships no C++
// DDP: the engine all-reduces the gradients itself, distributed_training.h).
// The process group is set up from the environment torchrun and train.sbatch
// set: RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT. Under srun, SLURM_PROCID
// and SLURM_STEP_NUM_TASKS stand in for the first two; a one-node step
// defaults MASTER_ADDR to 127.0.0.1 and every job step MASTER_PORT to one
// derived from SLURM_JOB_ID (else 29500). No torch in this header.
#include <optional>
#include <string>

namespace wildocc {

struct DistributedSetup {
  int rank = 0, world = 1;
  std::string master_addr;
  int master_port = 29500;
  double timeout_s = 30;  // reaching the master and meeting every rank (WILDOCC_DIST_TIMEOUT)
};

// nullopt for a one-process run (no WORLD_SIZE / SLURM_NTASKS above 1). Throws
// Error, naming the variable, for a rank outside the world, a bad number, or a
// missing MASTER_ADDR.
std::optional<DistributedSetup> distributed_from_environment();

// This process's rank (0 for a one-process run): only rank 0 shows progress,
// writes checkpoints and logs.
int distributed_rank();

}  // namespace wildocc
