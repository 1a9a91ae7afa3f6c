#pragma once
// The process group of a multi-process training run (distributed.h): one
// Gloo group over a TCPStore served by rank 0. Internal to the OFFOcc engine.
#include <torch/torch.h>

#include <memory>
#include <vector>

#include "core/offocc/distributed.h"

namespace wildocc {

class TrainingGroup {
 public:
  // Connects every rank; throws Error within the setup's timeout when the
  // master cannot be reached or a rank does not come.
  explicit TrainingGroup(const DistributedSetup& setup);
  ~TrainingGroup();
  int rank() const { return setup_.rank; }
  int size() const { return setup_.world; }

  // Rank 0's values into every rank's tensors (the start weights).
  void broadcast(const std::vector<torch::Tensor>& tensors);
  // Every parameter's gradient becomes the mean over the ranks that had data
  // this step (`contributed`: this rank had a non-empty slice of the batch).
  void average_gradients(const std::vector<torch::Tensor>& parameters, bool contributed);
  // The sums of `values` over the ranks, in place.
  void sum(std::vector<double>& values);

 private:
  struct Impl;
  DistributedSetup setup_;
  std::unique_ptr<Impl> impl_;
};

// FNV-1a of the parameters' bytes in order: equal on every rank that holds the same weights.
uint64_t parameter_checksum(const std::vector<torch::Tensor>& parameters);

}  // namespace wildocc
