#pragma once
// One thread budget for every parallel stage of a process: TBB's loops, and
// LibTorch's intra-op pool (offocc reads thread_budget()). Open3D's Poisson
// runs on one thread whatever the budget: on more its output changes run to run
// (docs/ground-truth-pipeline.md, determinism). Outputs never depend on the
// budget; only the time does.
//
// The budget is --threads N when given, else SLURM_CPUS_PER_TASK (a Slurm task
// sharing a node must stay inside its allocation: oversubscribed threads spin),
// else the machine's cores.
#include <optional>

namespace wildocc {

// The budget a process would take: `requested` (> 0), else the environment, else the cores.
int resolve_thread_budget(std::optional<int> requested = std::nullopt);
// Sets the budget for the rest of the process (TBB's global limit included).
void apply_thread_budget(int threads);
// The budget applied, or the resolved default when none was.
int thread_budget();

}  // namespace wildocc
