#include "core/offocc/distributed.h"

#include <cstdlib>
#include <limits>
#include <string>

#include "core/common/error.h"

namespace wildocc {

namespace {
std::optional<std::string> env(const char* name) {
  const char* text = std::getenv(name);
  if (!text || !*text) return std::nullopt;
  return std::string(text);
}

std::optional<long> env_number(const char* name, long low, long high) {
  const auto text = env(name);
  if (!text) return std::nullopt;
  char* end = nullptr;
  const long value = std::strtol(text->c_str(), &end, 10);
  if (*end != '\0' || value < low || value > high)
    throw Error(std::string(name) + "='" + *text + "' is not a number from " + std::to_string(low) + " to " + std::to_string(high));
  return value;
}

// torchrun's variables first, then srun's.
std::optional<long> first_of(const char* a, const char* b, long low, long high) {
  if (auto v = env_number(a, low, high)) return v;
  return env_number(b, low, high);
}
}  // namespace

std::optional<DistributedSetup> distributed_from_environment() {
  // SLURM_STEP_NUM_TASKS, not SLURM_NTASKS: the batch script of an
  // --ntasks=2 job sees 2 too, but it is one process, not a rank.
  const auto world = first_of("WORLD_SIZE", "SLURM_STEP_NUM_TASKS", 1, 65536);
  if (!world || *world == 1) return std::nullopt;
  DistributedSetup s;
  s.world = static_cast<int>(*world);
  const auto rank = first_of("RANK", "SLURM_PROCID", 0, 65535);
  if (!rank) throw Error("WORLD_SIZE is " + std::to_string(s.world) + " but RANK (or SLURM_PROCID) is not set");
  if (*rank >= s.world)
    throw Error("RANK " + std::to_string(*rank) + " is outside a world of " + std::to_string(s.world) + " processes");
  s.rank = static_cast<int>(*rank);
  // A one-node srun step needs no address; a port from the job id keeps two jobs on a node apart.
  const bool one_node_step = env("SLURM_STEP_NUM_NODES") == std::optional<std::string>("1") && !env("WORLD_SIZE");
  const auto master = one_node_step ? env("MASTER_ADDR").value_or("127.0.0.1") : env("MASTER_ADDR");
  if (!master)
    throw Error("a training run of " + std::to_string(s.world) +
                " processes needs MASTER_ADDR (rank 0's host) and MASTER_PORT; packaging/slurm/train.sbatch sets both");
  s.master_addr = *master;
  const auto job = env_number("SLURM_JOB_ID", 0, std::numeric_limits<long>::max());
  s.master_port = static_cast<int>(env_number("MASTER_PORT", 1, 65535).value_or(job ? 20000 + *job % 40000 : 29500));
  if (const auto timeout = env_number("WILDOCC_DIST_TIMEOUT", 1, 86400)) s.timeout_s = static_cast<double>(*timeout);
  return s;
}

int distributed_rank() {
  try {
    const auto setup = distributed_from_environment();
    return setup ? setup->rank : 0;
  } catch (const Error&) {
    return 0;  // the training run itself reports the bad variable
  }
}

}  // namespace wildocc
