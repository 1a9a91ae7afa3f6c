#include "core/common/thread_budget.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/common/error.h"

namespace wildocc {

namespace {
std::mutex budget_mutex;
int applied = 0;
std::unique_ptr<tbb::global_control> tbb_limit;

int cores() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

std::optional<int> slurm_cpus() {
  const char* text = std::getenv("SLURM_CPUS_PER_TASK");
  if (!text || !*text) return std::nullopt;
  char* end = nullptr;
  const long value = std::strtol(text, &end, 10);
  if (*end != '\0' || value < 1 || value > 4096)
    throw Error(std::string("SLURM_CPUS_PER_TASK='") + text + "' is not a thread count (1-4096)");
  return static_cast<int>(value);
}
}  // namespace

int resolve_thread_budget(std::optional<int> requested) {
  if (requested && *requested > 0) return *requested;
  if (const auto slurm = slurm_cpus()) return *slurm;
  return cores();
}

void apply_thread_budget(int threads) {
  if (threads < 1) throw Error("the thread budget must be at least 1, not " + std::to_string(threads));
  const std::lock_guard guard(budget_mutex);
  tbb_limit.reset();  // one limit at a time: TBB takes the smallest of those alive
  tbb_limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
  applied = threads;
}

int thread_budget() {
  const std::lock_guard guard(budget_mutex);
  return applied > 0 ? applied : resolve_thread_budget();
}

}  // namespace wildocc
