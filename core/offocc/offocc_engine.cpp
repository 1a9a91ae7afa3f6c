// Torch first: Qt's keywords (none here) and torch's do not mix (MEASURED.md).
#include <torch/torch.h>

#include "core/common/heap_policy.h"
#include "core/common/thread_budget.h"
#include "core/offocc/distributed_training.h"
#include "core/offocc/offocc_engine.h"

#include <tbb/parallel_for.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <thread>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/folder_lock.h"
#include "core/formats/labels_folder.h"
#include "core/common/progress.h"
#include "core/formats/occupancy_io.h"
#include "core/grid/occupancy_grid.h"
#include "core/metrics/confusion.h"
#include "core/offocc/baselines.h"
#include "core/offocc/checkpoint_set.h"
#include "core/offocc/checkpoint_weights.h"
#include "core/ontology/ontology.h"
#include "core/offocc/model/losses.h"
#include "core/offocc/model/offocc_model.h"
#include "core/offocc/training_starts.h"
#include "core/pipeline/generate.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string modality_name(int modality) {
  static const char* names[] = {"lidar", "camera", "fusion"};
  if (modality < 0 || modality > 2) throw Error("modality must be lidar, camera or fusion");
  return names[modality];
}

int parse_modality(const std::string& name) {
  for (int m = 0; m < 3; ++m)
    if (modality_name(m) == name) return m;
  throw Error("unknown modality '" + name + "': expected lidar, camera or fusion");
}

namespace {

// Torch's CPU tensors here are 1–30 MB; glibc serves those by mmap, and on
// this kind of VM every fresh page faults at ~10 µs: a training step spent
// 40 % of its time in the kernel. Keeping them on the reused heap removes it.
// LibTorch's default is the physical cores (1 on a 2-vCPU VM): use the budget (all cores unless --threads or Slurm say otherwise).
void use_threads(int threads) {
  torch::set_num_threads(threads > 0 ? threads : thread_budget());
}

void keep_large_allocations_on_the_heap() { keep_freed_memory_on_the_heap(size_t{32} << 20, size_t{1} << 30); }

torch::Device pick_device() { return torch::cuda::is_available() ? torch::Device(torch::kCUDA) : torch::Device(torch::kCPU); }

GridSpec grid_of_labels(const fs::path& labels) { return model_grid_of_labels(labels); }

GridSpec grid_of(const std::vector<DataSource>& sources) { return model_grid_of(sources); }

template <typename T>
torch::Tensor tensor_of(const std::vector<T>& values, std::vector<int64_t> shape, torch::Dtype dtype) {
  return torch::from_blob(const_cast<T*>(values.data()), shape, dtype).clone();
}

FrameTensors frame_tensors(const std::vector<const FrameArrays*>& frames, const OffoccConfig& c, torch::Device device) {
  std::vector<torch::Tensor> lidar, image, frustum;
  const auto g = c.grid;
  for (const FrameArrays* f : frames) {
    lidar.push_back(tensor_of(f->lidar, {4, g[0], g[1], g[2]}, torch::kFloat));
    image.push_back(tensor_of(f->image, {3, c.image_height, c.image_width}, torch::kFloat));
    frustum.push_back(tensor_of(*f->frustum, {static_cast<int64_t>(f->frustum->size())}, torch::kLong));
  }
  return {torch::stack(lidar).to(device), torch::stack(image).to(device), torch::stack(frustum).to(device)};
}

struct Batch {
  ModelInput input;
  torch::Tensor labels, depth;
};

Batch collate(const std::vector<OffoccSample>& samples, const OffoccConfig& c, torch::Device device) {
  Batch b;
  std::vector<const FrameArrays*> current;
  std::vector<torch::Tensor> labels, depth;
  for (const auto& s : samples) {
    current.push_back(&s.current);
    depth.push_back(tensor_of(s.current.depth, {c.feature_height(), c.feature_width()}, torch::kFloat));
    if (!s.labels.empty()) labels.push_back(tensor_of(s.labels, {c.grid[0], c.grid[1], c.grid[2]}, torch::kByte).to(torch::kLong));
  }
  b.input.current = frame_tensors(current, c, device);
  b.depth = torch::stack(depth).to(device);
  if (!labels.empty()) b.labels = torch::stack(labels).to(device);
  for (size_t f = 0; f < samples.front().previous.size(); ++f) {
    std::vector<const FrameArrays*> prev;
    std::vector<torch::Tensor> warp;
    for (const auto& s : samples) {
      prev.push_back(&s.previous[f]);
      warp.push_back(tensor_of(s.warp[f], {static_cast<int64_t>(s.warp[f].size())}, torch::kLong));
    }
    b.input.previous.push_back(frame_tensors(prev, c, device));
    b.input.warp.push_back(torch::stack(warp).to(device));
  }
  return b;
}

std::vector<OffoccSample> load(const OffoccDataset& data, const std::vector<size_t>& items, bool previous) {
  std::vector<OffoccSample> out(items.size());
  tbb::parallel_for(size_t(0), items.size(), [&](size_t n) { out[n] = data.get(items[n], previous); });
  return out;
}

void accumulate(ConfusionMatrix& cm, const torch::Tensor& labels, const torch::Tensor& prediction) {
  const auto t = labels.to(torch::kCPU).to(torch::kByte).contiguous();
  const auto p = prediction.to(torch::kCPU).to(torch::kByte).contiguous();
  // cm[truth][prediction] by one bincount over truth·256 + prediction.
  const auto counts = (t.to(torch::kLong) * 256 + p.to(torch::kLong)).flatten().bincount({}, 256 * 256);
  const auto* c = counts.data_ptr<int64_t>();
  for (int a = 0; a < 256; ++a)
    for (int b = 0; b < 256; ++b)
      if (c[a * 256 + b] && a != kIgnoreLabel) cm.add(static_cast<uint8_t>(a), static_cast<uint8_t>(b), static_cast<uint64_t>(c[a * 256 + b]));
}

// Held-out scores as `wildocc eval` computes them, and the loss: the mean
// unweighted cross-entropy per labelled voxel (the negative log-likelihood of
// the truth), comparable across models and class-weight settings.
HeldOutScores validate(OffoccModel& model, const OffoccDataset& data, const OffoccConfig& c, size_t max_scans,
                       torch::Device device, Progress& progress) {
  torch::NoGradGuard no_grad;
  model->eval();
  ConfusionMatrix cm;
  HeldOutScores scores;
  const size_t n = max_scans ? std::min(max_scans, data.size()) : data.size();
  const size_t step = std::max<size_t>(1, data.size() / std::max<size_t>(1, n));
  for (size_t i = 0; i < data.size(); i += step) {
    progress.check_cancelled();
    const auto samples = load(data, {i}, c.temporal);
    const Batch b = collate(samples, c, device);
    const ModelOutput out = model->forward(b.input);
    const auto& logits = out.logits;
    if (out.depth_logits.defined()) scores.depth_loss += depth_kl_loss(out.depth_logits, b.depth, c.depth_min, c.depth_step).item<double>();
    scores.loss += torch::nn::functional::cross_entropy(
                       logits, b.labels, torch::nn::functional::CrossEntropyFuncOptions().ignore_index(kIgnoreLabel))
                       .item<double>();
    accumulate(cm, b.labels, model->labels(logits));
    ++scores.scans;
  }
  model->train();
  scores.loss /= std::max<size_t>(1, scores.scans);
  scores.depth_loss /= std::max<size_t>(1, scores.scans);
  scores.iou = cm.geometry_iou();
  scores.miou = cm.miou(Ontology::default_ontology().evaluated_ids());  // as wildocc eval
  return scores;
}

void write_log(const fs::path& out, const std::vector<EpochLog>& epochs) {
  std::string csv = "epoch,loss,ce,lovasz,depth,distill,val_iou,val_miou,seconds,val_loss,val_depth\n";
  for (const auto& e : epochs)
    csv += std::to_string(e.epoch) + "," + std::to_string(e.loss) + "," + std::to_string(e.ce) + "," + std::to_string(e.lovasz) +
           "," + std::to_string(e.depth) + "," + std::to_string(e.distill) + "," + std::to_string(e.val_iou) + "," +
           std::to_string(e.val_miou) + "," + std::to_string(e.seconds) + "," + std::to_string(e.val_loss) + "," +
           std::to_string(e.val_depth) + "\n";
  write_file_atomically(out / "log.csv", csv);
  // The curves: training loss (left axis, red) and val IoU / mIoU (0–100, blue / green).
  const int w = 640, h = 360, m = 40;
  cv::Mat plot(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::rectangle(plot, {m, m / 2}, {w - m / 2, h - m}, cv::Scalar(0, 0, 0));
  double max_loss = 1e-9;
  for (const auto& e : epochs) max_loss = std::max(max_loss, e.loss);
  const auto x_of = [&](size_t n) { return m + static_cast<int>((w - 1.5 * m) * (n + 1) / std::max<size_t>(1, epochs.size())); };
  const auto y_of = [&](double v) { return h - m - static_cast<int>((h - 1.5 * m) * v); };
  for (size_t n = 1; n < epochs.size(); ++n) {
    cv::line(plot, {x_of(n - 1), y_of(epochs[n - 1].loss / max_loss)}, {x_of(n), y_of(epochs[n].loss / max_loss)}, {40, 40, 220}, 2);
    cv::line(plot, {x_of(n - 1), y_of(epochs[n - 1].val_iou)}, {x_of(n), y_of(epochs[n].val_iou)}, {220, 90, 40}, 2);
    cv::line(plot, {x_of(n - 1), y_of(epochs[n - 1].val_miou)}, {x_of(n), y_of(epochs[n].val_miou)}, {40, 160, 40}, 2);
  }
  cv::putText(plot, "loss (red, max " + std::to_string(max_loss).substr(0, 5) + "), val IoU (blue), val mIoU (green), by epoch",
              {m, h - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0});
  std::vector<uchar> png;
  cv::imencode(".png", plot, png);
  write_file_atomically(out / "curves.png", std::string(png.begin(), png.end()));
}

// The camera model's decision bias, chosen as the ego prior's threshold is:
// the empty-class bias with the best geometry IoU on (at most `scans` of) the
// training scans. The losses (Lovász above all) move the logits away from the
// calibrated probabilities the prior's threshold was set for, and the trained
// model marked 19-21 k voxels a scan occupied against the truth's 12-13 k
// (docs/offocc.md). A voxel is predicted occupied when its best non-empty
// logit passes the empty one plus the bias: a sweep over the histogram of
// their difference finds the best bias.
void calibrate_decision_bias(OffoccModel& model, const OffoccDataset& train, const OffoccConfig& c, size_t scans,
                             torch::Device device, Progress& progress) {
  torch::NoGradGuard no_grad;
  auto buffers = model->named_buffers(false);  // outlives the pointer into it
  torch::Tensor* bias = buffers.find("decision_bias");
  if (!bias) return;
  constexpr int kBins = 4000;
  constexpr double kLow = -20, kHigh = 20;  // logit differences beyond saturate into the end bins
  std::vector<int64_t> occupied(kBins, 0), empty(kBins, 0);
  model->eval();
  const size_t n = std::min(scans, train.size());
  const size_t step = std::max<size_t>(1, train.size() / std::max<size_t>(1, n));
  progress.begin("calibrating the decision bias", (train.size() + step - 1) / step);
  size_t done = 0;
  for (size_t i = 0; i < train.size(); i += step) {
    progress.check_cancelled();
    const Batch b = collate(load(train, {i}, c.temporal), c, device);
    const auto logits = model->forward(b.input).logits.to(torch::kCPU);
    const auto labels = b.labels.to(torch::kCPU).flatten();
    const auto non_empty = torch::cat({logits.slice(1, 0, kEmpty), logits.slice(1, kEmpty + 1)}, 1).amax(1);
    const auto margin = (logits.select(1, kEmpty) - non_empty).flatten();  // occupied iff margin < -bias
    const auto bin = ((margin - kLow) * (kBins / (kHigh - kLow))).floor().clamp(0, kBins - 1).to(torch::kLong);
    const auto known = labels != kIgnoreLabel;
    const auto is_empty = labels == kEmpty;
    const auto count = [&](const torch::Tensor& mask, std::vector<int64_t>& into) {
      const auto h = bin.masked_select(mask).bincount({}, kBins);
      const auto* data = h.data_ptr<int64_t>();
      for (int k = 0; k < kBins; ++k) into[static_cast<size_t>(k)] += data[k];
    };
    count(known & is_empty, empty);
    count(known & ~is_empty, occupied);
    progress.advance(++done);
  }
  progress.end();
  model->train();
  int64_t all_occupied = 0;
  for (int64_t v : occupied) all_occupied += v;
  if (all_occupied == 0) return;
  // Predicting the bins below k occupied: true positives, false positives.
  int64_t tp = 0, fp = 0;
  double best_iou = -1;
  int best_k = 0;
  for (int k = 0; k <= kBins; ++k) {
    const double iou = static_cast<double>(tp) / static_cast<double>(all_occupied + fp);
    if (iou > best_iou) best_iou = iou, best_k = k;
    if (k < kBins) tp += occupied[static_cast<size_t>(k)], fp += empty[static_cast<size_t>(k)];
  }
  const double threshold = kLow + best_k * (kHigh - kLow) / kBins;  // occupied iff margin < threshold
  bias->zero_();
  (*bias)[0][kEmpty].fill_(-threshold);
}

// A resumed run keeps the architecture it was saved with: the optimizer's
// state is per parameter, so a model built with another set cannot take it
// (a run from before the camera's prior, resumed by a build that defaults it on).
OffoccConfig with_the_saved_architecture(OffoccConfig c, const fs::path& out) {
  const fs::path meta = out / "checkpoint.json";
  try {
    const OffoccConfig saved = OffoccConfig::from_json(nlohmann::json::parse(read_file(meta)).at("config").dump());
    c.lidar_skip = saved.lidar_skip;
    c.camera_ego_prior = saved.camera_ego_prior;
    c.camera_depth_prior = saved.camera_depth_prior;
    c.camera_learn_depth = saved.camera_learn_depth;
    c.camera_correction_gain = saved.camera_correction_gain;
  } catch (const std::exception& e) {
    throw DataError(meta, e.what());
  }
  return c;
}

// One scan's labels [X, Y, Z] as bytes on the CPU, for writing.
torch::Tensor predicted_labels(OffoccModel& model, const Batch& b) {
  return model->labels(model->forward(b.input).logits).squeeze(0).to(torch::kCPU).to(torch::kByte).contiguous();
}

std::vector<EpochLog> read_log(const fs::path& file) {
  std::vector<EpochLog> epochs;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) v.push_back(std::stod(f));
    if (v.size() < 9 || v.size() > 11) continue;  // 9: written before val_loss, 10: before val_depth
    v.resize(11, 0.0);
    epochs.push_back({static_cast<int>(v[0]), v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10]});
  }
  return epochs;
}

}  // namespace

TrainReport train_offocc(const TrainOptions& o, Progress& progress) {
  // First, so a rank that cannot reach the others fails before loading any data.
  const auto setup = distributed_from_environment();
  std::optional<TrainingGroup> group;
  if (setup) group.emplace(*setup);
  const bool lead = !group || group->rank() == 0;  // validates, writes the checkpoint and the log
  const bool resuming = o.resume && fs::exists(o.out / "checkpoint.json");
  const OffoccConfig c = resuming ? with_the_saved_architecture(o.config, o.out) : o.config;
  keep_large_allocations_on_the_heap();
  torch::manual_seed(o.seed);
  use_threads(o.threads);
  const torch::Device device = pick_device();
  const GridSpec grid = grid_of(o.train);
  const OffoccDataset train_set(o.train, c, grid);
  std::optional<OffoccDataset> val_set;
  if (!o.val.empty()) val_set.emplace(o.val, c, grid);
  if (lead) fs::create_directories(o.out);

  // Class weights (1 / ln(1.02 + frequency))^power: empty air dominates the
  // voxels; power 1 is the usual weighting, smaller powers soften it
  // (docs/offocc.md measures what each does to IoU).
  const auto freq = train_set.class_frequency(50);
  double total = 0;
  for (double f : freq) total += f;
  std::vector<float> weights;
  for (double f : freq)
    weights.push_back(static_cast<float>(std::pow(1.0 / std::log(1.02 + f / std::max(total, 1.0)), c.class_weight_power)));
  const auto class_weights = torch::tensor(weights).to(device);

  const auto modality = static_cast<Modality>(o.modality);
  OffoccModel model(c, modality);
  model->to(device);
  // Not on --resume: the saved weights replace it below (a teacher or --init may still overwrite it).
  if (c.learned_copy_start && !resuming && model->named_parameters(false).contains("height_prior"))
    start_as_the_learned_copy(model, train_set, c, 50);
  if (c.camera_ego_prior && !resuming && model->named_parameters(false).contains("ego_prior"))
    start_as_the_ego_prior(model, o.train, grid, c, 50, progress);
  if (c.camera_depth_prior && !resuming && model->named_parameters(true).contains("camera_branch.depth_prior"))
    start_with_the_depth_prior(model, train_set, c, 50);
  // The fusion takes the camera's weights first and the LiDAR's last, so the
  // names both have (the head) come from the LiDAR model: the camera's head
  // is a correction to its ego prior, which the fusion has not.
  if (o.camera && modality == Modality::Fusion) copy_matching(*load_checkpoint(*o.camera, device).model, *model);
  std::optional<LoadedCheckpoint> teacher;
  if (o.teacher) {
    teacher = load_checkpoint(*o.teacher, device);
    if (teacher->modality != 0) throw Error("--teacher must be a LiDAR checkpoint");
    if (modality == Modality::Fusion) copy_matching(*teacher->model, *model);
    teacher->model->eval();
    for (auto& p : teacher->model->parameters()) p.set_requires_grad(false);
  }
  if (o.init && copy_matching(*load_checkpoint(*o.init, device).model, *model) == 0)
    throw DataError(*o.init, "no parameter of this checkpoint matches the model (name and shape)");
  const bool distill = modality == Modality::Camera && o.distill && teacher;
  if (modality == Modality::Camera && o.distill && !teacher) throw Error("camera training with distillation needs --teacher LIDAR_CKPT");

  if (group) {  // every rank starts from rank 0's weights
    group->broadcast(model->parameters());
    group->broadcast(model->buffers());
  }
  torch::optim::AdamW optimizer(model->parameters(), torch::optim::AdamWOptions(c.lr).weight_decay(c.weight_decay));
  TrainReport report;
  report.rank = group ? group->rank() : 0;
  report.world = group ? group->size() : 1;
  const size_t ranks = static_cast<size_t>(report.world), rank = static_cast<size_t>(report.rank);
  int first_epoch = 0;
  double best = -1;
  if (resuming) {
    LoadedCheckpoint previous = load_checkpoint(o.out, device);
    copy_matching(*previous.model, *model);
    const fs::path optimizer_file = committed_checkpoint_file(o.out, "optimizer.pt", previous.meta);
    if (fs::exists(optimizer_file)) load_torch_file(optimizer, optimizer_file);
    settle_checkpoint(o.out, kWeightFiles, previous.meta);
    first_epoch = previous.epoch;
    best = previous.best_miou;
    report.epochs = read_log(o.out / "log.csv");  // the curves keep the earlier epochs
  }
  // The untrained model's held-out scores: what training must improve on.
  if (lead && val_set && first_epoch == 0) report.initial_val = validate(model, *val_set, c, o.max_val_scans, device, progress);
  std::mt19937 rng(o.seed);
  for (int epoch = first_epoch; epoch < c.epochs; ++epoch) {
    const auto start = Clock::now();
    std::vector<size_t> order(train_set.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    if (o.max_train_scans && order.size() > o.max_train_scans) order.resize(o.max_train_scans);
    const size_t step = c.batch * ranks;  // scans per optimiser step, over all ranks
    const size_t batches = (order.size() + step - 1) / step;
    EpochLog log;
    log.epoch = epoch + 1;
    model->train();
    std::string label = "epoch " + std::to_string(epoch + 1) + "/" + std::to_string(c.epochs);
    if (!report.epochs.empty()) {
      char last[96];
      std::snprintf(last, sizeof last, " (last: loss %.3f, val IoU %.1f, mIoU %.1f)", report.epochs.back().loss,
                    100 * report.epochs.back().val_iou, 100 * report.epochs.back().val_miou);
      label += last;
    }
    progress.begin(label, batches);
    for (size_t n = 0; n < batches; ++n) {
      progress.check_cancelled();
      // This rank's slice of the step's scans; the last step may leave a rank none.
      const size_t begin = std::min(order.size(), n * step + rank * c.batch);
      const std::vector<size_t> items(order.begin() + begin, order.begin() + std::min(order.size(), begin + c.batch));
      if (items.empty()) {
        optimizer.zero_grad();
        group->average_gradients(model->parameters(), false);
        optimizer.step();
        progress.advance(n + 1);
        continue;
      }
      const Batch b = collate(load(train_set, items, c.temporal), c, device);
      const ModelOutput out = model->forward(b.input);
      const auto ce = torch::nn::functional::cross_entropy(
          out.logits, b.labels, torch::nn::functional::CrossEntropyFuncOptions().weight(class_weights).ignore_index(kIgnoreLabel));
      const auto lovasz = lovasz_softmax(out.logits, b.labels);
      auto loss = ce + c.lovasz_weight * lovasz;
      if (out.depth_logits.defined()) {
        const auto depth = depth_kl_loss(out.depth_logits, b.depth, c.depth_min, c.depth_step);
        loss = loss + c.depth_weight * depth;
        log.depth += depth.item<double>();
      }
      if (distill) {
        torch::Tensor target;
        {
          torch::NoGradGuard no_grad;
          target = teacher->model->forward(b.input).lidar_volume;
        }
        const auto d = distillation_loss(out.camera_volume, target, occupied_mask(b.labels, c.volume_stride));
        loss = loss + c.lambda_distill * d;
        log.distill += d.item<double>();
      }
      optimizer.zero_grad();
      loss.backward();
      if (group) group->average_gradients(model->parameters(), true);
      optimizer.step();
      log.loss += loss.item<double>();
      log.ce += ce.item<double>();
      log.lovasz += lovasz.item<double>();
      progress.advance(n + 1);
    }
    progress.end();
    // The log shows the mean over every rank's steps (each rank's slice a step).
    double* const terms[] = {&log.loss, &log.ce, &log.lovasz, &log.depth, &log.distill};
    std::vector<double> sums;
    for (double* term : terms) sums.push_back(*term);
    size_t steps_with_scans = 0;
    for (size_t n = 0; n < batches; ++n) steps_with_scans += n * step + rank * c.batch < order.size();
    sums.push_back(static_cast<double>(steps_with_scans));
    if (group) group->sum(sums);
    for (size_t i = 0; i < std::size(terms); ++i) *terms[i] = sums[i] / std::max(1.0, sums.back());
    if (!lead) {
      report.epochs.push_back(log);
      continue;
    }
    if (o.calibrate && modality == Modality::Camera) calibrate_decision_bias(model, train_set, c, 50, device, progress);
    if (val_set) {
      const HeldOutScores v = validate(model, *val_set, c, o.max_val_scans, device, progress);
      std::tie(log.val_loss, log.val_iou, log.val_miou, log.val_depth) = std::tuple(v.loss, v.iou, v.miou, v.depth_loss);
    }
    log.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    report.epochs.push_back(log);
    best = std::max(best, log.val_miou);
    const nlohmann::json meta = {{"config", nlohmann::json::parse(c.to_json())}, {"modality", modality_name(o.modality)},
                                 {"epoch", epoch + 1}, {"best_val_miou", best}, {"last_val_iou", log.val_iou},
                                 {"last_val_miou", log.val_miou}, {"distill", distill},
                                 {"teacher", o.teacher ? o.teacher->string() : ""}};
    try {
      save_atomically(model, pending_checkpoint_file(o.out, "model.pt"));
      save_atomically(optimizer, pending_checkpoint_file(o.out, "optimizer.pt"));
    } catch (...) {
      discard_pending_checkpoint(o.out, kWeightFiles);  // the previous set stands
      throw;
    }
    commit_checkpoint(o.out, kWeightFiles, meta);
    write_log(o.out, report.epochs);
  }
  report.checkpoint = o.out;
  report.parameter_checksum = parameter_checksum(model->parameters());
  return report;
}

HeldOutScores score_offocc(const fs::path& checkpoint, const std::vector<DataSource>& data, Progress& progress,
                           size_t max_scans, int threads) {
  use_threads(threads);
  const torch::Device device = pick_device();
  LoadedCheckpoint l = load_checkpoint(checkpoint, device);
  const OffoccDataset set(data, l.config, grid_of(data));
  return validate(l.model, set, l.config, max_scans, device, progress);
}

InferReport infer_offocc(const fs::path& checkpoint, const DataSource& source, const fs::path& out, Progress& progress,
                         int threads) {
  use_threads(threads);
  const torch::Device device = pick_device();
  LoadedCheckpoint l = load_checkpoint(checkpoint, device);
  l.model->eval();
  torch::NoGradGuard no_grad;
  DataSource unlabelled = source;
  unlabelled.labels.reset();
  const GridSpec grid = source.labels ? grid_of_labels(*source.labels) : GridSpec::paper_default();
  const OffoccDataset data({unlabelled}, l.config, grid);
  fs::create_directories(out);
  const FolderLock lock = FolderLock::acquire(out, "wildocc infer");  // one writer per folder (output_folder.h)
  record_labels_folder(out, OccupancyFormat::WildOcc, grid);
  InferReport r;
  double ms = 0;
  progress.begin("infer", data.size());
  for (size_t i = 0; i < data.size(); ++i) {
    progress.check_cancelled();
    const Batch b = collate(load(data, {i}, l.config.temporal), l.config, device);
    const auto start = Clock::now();
    const auto prediction = predicted_labels(l.model, b);
    ms += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    write_prediction(out, data, i, grid, prediction.data_ptr<uint8_t>());
    ++r.scans;
    progress.advance(i + 1);
  }
  progress.end();
  r.mean_ms = r.scans ? ms / r.scans : 0;
  r.peak_rss_gb = peak_rss_gb();
  return r;
}

void write_prediction(const fs::path& out, const OffoccDataset& data, size_t item, const GridSpec& grid, const uint8_t* labels) {
  OccupancyGrid g(grid.dims);
  std::copy(labels, labels + g.size(), g.labels().begin());
  const Sequence& seq = data.sequence_of(item);
  write_occupancy(out / (layout::frame_name(seq.frame(data.scan_of(item))) + ".npy"), g, OccupancyFormat::WildOcc, grid,
                  seq.ontology());
}

OccupancyGrid predict_scan(const fs::path& checkpoint, const fs::path& sequence, size_t scan, int threads) {
  use_threads(threads);
  const torch::Device device = pick_device();
  LoadedCheckpoint l = load_checkpoint(checkpoint, device);
  l.model->eval();
  torch::NoGradGuard no_grad;
  const GridSpec grid = GridSpec::paper_default();
  DataSource source;
  source.sequence = sequence;
  const OffoccDataset data({source}, l.config, grid);
  size_t item = data.size();
  for (size_t i = 0; i < data.size(); ++i)
    if (data.scan_of(i) == scan) item = i;
  if (item == data.size()) throw Error("scan " + std::to_string(scan) + " has no image to predict from");
  const Batch b = collate(load(data, {item}, l.config.temporal), l.config, device);
  const auto prediction = predicted_labels(l.model, b);
  OccupancyGrid g(grid.dims);
  std::copy(prediction.data_ptr<uint8_t>(), prediction.data_ptr<uint8_t>() + g.size(), g.labels().begin());
  return g;
}

}  // namespace wildocc
