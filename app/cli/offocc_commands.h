#pragma once
// The OFFOcc subcommands live in the wildocc-offocc helper, the one CLI
// executable that links LibTorch: loading it and running its initialisers took
// 0.55 s of every `wildocc` start (measured: an empty main linked to
// libtorch_cpu). `wildocc` lists them in its help and hands their command
// lines to the helper (main.cpp).
#include <cstring>
#include <string>

namespace wildocc::cli {

struct OffoccCommand {
  const char* name;
  const char* description;
};

inline constexpr OffoccCommand kOffoccCommands[] = {
    {"train", "Train OFFOcc (LiDAR, camera with distillation, or fusion) on generated ground truth"},
    {"infer", "Predict occupancy with a checkpoint (or a TorchScript model) into the ground-truth format"},
    {"baseline", "Write a trivial baseline's predictions: empty, the per-height most frequent class, or the LiDAR copy"},
    {"ablate", "Train the ablation rows (temporal, distillation, ego-prior start, fusion) over seeds, score them on the eval data, print the table"},
};

inline const char* offocc_description(const std::string& name) {
  for (const auto& c : kOffoccCommands)
    if (name == c.name) return c.description;
  return "";
}

inline bool is_offocc_command(const char* name) {
  for (const auto& c : kOffoccCommands)
    if (std::strcmp(name, c.name) == 0) return true;
  return false;
}

}  // namespace wildocc::cli
