#pragma once
// Occupancy metrics as OpenOccupancy / SurroundOcc compute them (SPEC §5):
// a confusion matrix cm[gt][pred] summed over a split, geometry IoU on
// occupied-vs-empty, per-class IoU and mIoU over the evaluated classes.
// Voxels whose truth is 255 (ignore) are dropped from every count.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace wildocc {

class OccupancyGrid;

class ConfusionMatrix {
 public:
  // `mask` (optional): only voxels with mask != 0 count. A prediction of 255
  // counts as empty (a model never abstains); how many there were, per truth
  // class, is kept beside (predicted_ignore) for ground truth scored against
  // exact truth, where 255 says "occupied, class unknown".
  void add(const OccupancyGrid& truth, const OccupancyGrid& prediction, const std::vector<uint8_t>* mask = nullptr);
  void add(uint8_t truth, uint8_t prediction, uint64_t count = 1) {
    if (prediction == kIgnorePrediction) ignored_[truth] += count, prediction = 0;
    cm_[index(truth, prediction)] += count;
  }
  uint64_t at(uint8_t truth, uint8_t prediction) const { return cm_[index(truth, prediction)]; }
  uint64_t total() const;
  void merge(const ConfusionMatrix& other) {
    for (size_t n = 0; n < cm_.size(); ++n) cm_[n] += other.cm_[n];
    for (size_t t = 0; t < ignored_.size(); ++t) ignored_[t] += other.ignored_[t];
  }
  // Takes back a matrix merged before (running totals over replaced parts).
  void unmerge(const ConfusionMatrix& other);

  double geometry_iou() const;
  double class_iou(uint8_t cls) const;  // NaN when the class is absent from truth and prediction
  // The mean IoU over those of `classes` with a defined IoU, i.e. present in
  // the truth or the prediction (a NaN-mean, numpy's nanmean: tests/bench/eval_numpy.py):
  // a class in neither leaves the mean, it does not count as 0. NaN when none is.
  double miou(const std::vector<uint8_t>& classes) const;
  // How many of `classes` that mean is taken over.
  size_t miou_class_count(const std::vector<uint8_t>& classes) const;
  // Voxels of truth class `truth` predicted 255 (counted as empty above).
  uint64_t predicted_ignore(uint8_t truth) const { return ignored_[truth]; }
  // Truth-occupied voxels predicted 255, over all truth-occupied voxels.
  double ignore_share_of_occupied() const;
  // Geometry IoU with a prediction of 255 counted occupied.
  double geometry_iou_ignore_occupied() const;

 private:
  static std::size_t index(uint8_t t, uint8_t p) { return static_cast<size_t>(t) * 256 + p; }
  static constexpr uint8_t kIgnorePrediction = 255;
  std::vector<uint64_t> cm_ = std::vector<uint64_t>(256 * 256, 0);
  std::vector<uint64_t> ignored_ = std::vector<uint64_t>(256, 0);
};

}  // namespace wildocc
