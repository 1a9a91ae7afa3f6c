#pragma once
// The trainer's starts: each sets parameters of a fresh OffoccModel from the
// training data so that the untrained network is a trivial baseline and
// training learns the correction (docs/offocc.md). Heavy (LibTorch): include
// from the trainer only.
#include <vector>

#include "core/grid/grid_spec.h"
#include "core/offocc/dataset.h"
#include "core/offocc/model/offocc_model.h"

namespace wildocc {

class Progress;

// height_prior ← ln P(label | hit or not, z layer) over `scans` training scans.
void start_as_the_learned_copy(OffoccModel& model, const OffoccDataset& train, const OffoccConfig& c, size_t scans);
// camera_branch.depth_prior ← the log of the mean depth target per feature pixel.
void start_with_the_depth_prior(OffoccModel& model, const OffoccDataset& train, const OffoccConfig& c, size_t scans);
// ego_prior and decision_bias ← `wildocc baseline prior`'s grid and threshold.
void start_as_the_ego_prior(OffoccModel& model, const std::vector<DataSource>& train, const GridSpec& grid,
                            const OffoccConfig& c, size_t scans, Progress& progress);

}  // namespace wildocc
