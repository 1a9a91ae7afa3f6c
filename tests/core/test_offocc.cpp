// OFFOcc: the samples (frustum, depth completion, warp, sweeps), the network's
// shapes for each modality, the losses, that training lowers the loss, and a
// TorchScript model exported by Debian's python3-torch run through the engine.
#include <torch/torch.h>

#include <QtTest/QtTest>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/common/progress.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/evaluate.h"
#include "core/offocc/baselines.h"
#include "core/offocc/checkpoint_set.h"
#include "core/offocc/dataset.h"
#include "core/offocc/model/losses.h"
#include "core/offocc/model/offocc_model.h"
#include "core/offocc/offocc_engine.h"
#include "core/offocc/torchscript_model.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/generate.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "tests/support/test_support.h"

using namespace wildocc;
namespace fs = std::filesystem;

// Held-out loss below 0.55 of the untrained model's. Seen on the unseen world
// of training_lowers_the_loss_and_writes_a_checkpoint: trained 0.35 of it
// (1.118 → 0.387), the same network with its head zeroed 0.78 (0.876, its
// LiDAR skip alone); 0.55 sits between them (their geometric mean is 0.52).
bool learned_on_held_out(const HeldOutScores& model, const HeldOutScores& untrained) {
  return model.loss < 0.55 * untrained.loss;
}

// A copy of checkpoint DIR with the prediction head's parameters zeroed: a
// network that learns nothing past its LiDAR skip.
fs::path with_zeroed_head(const fs::path& dir, const OffoccConfig& config) {
  OffoccModel model(config, Modality::Lidar);
  torch::load(model, committed_checkpoint_file(dir, "model.pt", nlohmann::json::parse(test::read_bytes(dir / "checkpoint.json"))).string());
  {
    torch::NoGradGuard no_grad;
    for (auto& item : model->named_parameters())
      if (item.key().rfind("head.", 0) == 0) item.value().zero_();
  }
  const fs::path copy = dir.string() + "-head-zeroed";
  fs::create_directories(copy);
  torch::save(model, (copy / "model.pt").string());
  auto meta = nlohmann::json::parse(test::read_bytes(dir / "checkpoint.json"));
  meta.erase("digests");
  test::write_bytes(copy / "checkpoint.json", meta.dump());
  return copy;
}

class TestOffocc : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path sequence_, labels_;
  fs::path unseen_, unseen_labels_;  // another world (another seed): held-out data

  OffoccConfig small_config() const {
    OffoccConfig c = OffoccConfig::tiny();
    c.batch = 2;
    c.temporal_spacing = 1;  // a 6-scan sequence still has distinct previous frames
    return c;
  }

  // A camera run of one step at lr 0 into OUT: its checkpoint is the model as
  // it starts (AdamW's decay is lr-scaled too, so nothing moves).
  TrainOptions untrained_camera_run(const std::string& out) const {
    TrainOptions o;
    o.config = small_config();
    o.config.epochs = 1;
    o.config.lr = 0;
    o.max_train_scans = 1;
    o.config.temporal = false;
    o.modality = 1;
    o.distill = false;
    o.train = {DataSource{sequence_, labels_, std::nullopt}};
    o.out = fs::path(tmp_.path().toStdString()) / out;
    o.threads = 2;
    return o;
  }

 private slots:
  void initTestCase() {
    torch::set_num_threads(2);
    sequence_ = test::synthesize_plot(tmp_.path().toStdString(), 6, 240, 150);
    labels_ = fs::path(tmp_.path().toStdString()) / "generated";
    SilentProgress quiet;
    GtConfig gt = GtConfig::paper_depths();
    gt.depth_ground = 7;
    gt.depth_non_ground = 8;
    generate_ground_truth(Sequence::open(sequence_), labels_, gt, quiet);
    unseen_ = test::synthesize_plot(fs::path(tmp_.path().toStdString()) / "unseen", 6, 240, 150, 17);
    unseen_labels_ = fs::path(tmp_.path().toStdString()) / "unseen-generated";
    generate_ground_truth(Sequence::open(unseen_), unseen_labels_, gt, quiet);
  }

  // --train ROOT@pt_train.lst:OUT: one source per sequence of the split, its
  // labels in OUT/<seq>/ in the format the folder records; a sequence without
  // camera calibration is refused, not run on a default camera.
  void a_dataset_root_and_split_give_training_sources() {
    const fs::path root = test::synthesize_release(fs::path(tmp_.path().toStdString()) / "download", 2, 8, 240, 150);
    const fs::path out = fs::path(tmp_.path().toStdString()) / "root-labels";
    for (const char* seq : {"00000", "00001"}) {
      fs::create_directories(out / seq);
      record_labels_folder(out / seq, std::string(seq) == "00001" ? OccupancyFormat::WildOccV1 : OccupancyFormat::WildOcc,
                           GridSpec::paper_default());
    }
    const auto sources = DataSource::parse_all(root.string() + "@pt_train.lst:" + out.string());
    QCOMPARE(sources.size(), size_t(2));
    QCOMPARE(sources[1].sequence, root / "00001");
    QCOMPARE(*sources[1].labels, out / "00001");
    QCOMPARE(sources[1].labels_format, OccupancyFormat::WildOccV1);
    QCOMPARE(sources[0].labels_format, OccupancyFormat::WildOcc);
    QCOMPARE(*sources[0].frames, (std::set<uint32_t>{0, 1, 2, 3, 4, 5}));
    QVERIFY(sources[0].from_root);
    // The older SEQ:LABELS@split form still selects the same frames.
    const DataSource old = DataSource::parse((root / "00000").string() + ":" + (out / "00000").string() + "@train");
    QCOMPARE(*old.frames, *sources[0].frames);
    QVERIFY_EXCEPTION_THROWN(DataSource::parse(root.string()), Error);  // two sequences where one is wanted
    fs::remove(root.parent_path() / "Rellis_3D/00001/transforms.yaml");
    WILDOCC_EXPECT_DATA_ERROR(OffoccDataset({sources[1]}, small_config(), GridSpec::paper_default()),
                              "no camera extrinsics (transforms.yaml): OFFOcc needs the camera calibration");
  }

  void a_sample_has_the_documented_shapes_and_content() {
    const OffoccConfig c = small_config();
    const OffoccDataset data({DataSource{sequence_, labels_, std::nullopt}}, c, GridSpec::paper_default());
    QCOMPARE(data.size(), size_t(6));
    const OffoccSample s = data.get(5, true);
    QCOMPARE(s.current.lidar.size(), size_t(4 * 100 * 100 * 40));
    QCOMPARE(s.current.image.size(), size_t(3 * c.image_height * c.image_width));
    QCOMPARE(s.current.frustum->size(), size_t(c.depth_bins() * c.feature_height() * c.feature_width()));
    QCOMPARE(s.previous.size(), size_t(3));
    QCOMPARE(s.warp[0].size(), size_t(c.volume_voxels()));
    QCOMPARE(s.labels.size(), size_t(100 * 100 * 40));
    // Six sweeps (all there are) give more occupied voxels than the first scan alone.
    const auto occupied = [](const FrameArrays& f) { return std::count(f.lidar.begin(), f.lidar.begin() + 400000, 1.0f); };
    QVERIFY(occupied(s.current) > occupied(data.get(0, false).current));
    // The camera looks ahead (+x): every frustum voxel is in front of the ego origin.
    const GridSpec volume = GridSpec::from_range({0, -10, -2, 20, 10, 6}, 0.4);
    size_t inside = 0;
    for (int64_t v : *s.current.frustum)
      if (v >= 0) {
        ++inside;
        QVERIFY(volume.unravel(static_cast<size_t>(v))[0] >= 0);
      }
    QVERIFY(inside > s.current.frustum->size() / 10);
    // The depth target is dense after completion and within the bins.
    size_t known = 0;
    for (float d : s.current.depth) known += d > 0;
    QVERIFY(known > s.current.depth.size() / 2);
    // The scan 1 back moves the world by the robot's motion: the warp is not the identity, and mostly valid.
    size_t valid = 0, same = 0;
    for (size_t v = 0; v < s.warp[0].size(); ++v) {
      valid += s.warp[0][v] >= 0;
      same += s.warp[0][v] == static_cast<int64_t>(v);
    }
    QVERIFY(valid > s.warp[0].size() * 8 / 10);
    QVERIFY(same < valid);
  }

  // The LiDAR copy: occupied exactly where the input's sweeps hit, empty
  // elsewhere; all grass untrained. The learned rule's labels agree with the
  // truth on more hit voxels than grass does, and its intensity bins add to
  // what the height layer alone gives (synthetic materials differ in intensity).
  void the_lidar_copy_labels_hit_voxels_by_height_and_intensity() {
    const GridSpec grid = GridSpec::paper_default();
    const OffoccDataset data({DataSource{sequence_, labels_, std::nullopt}}, small_config(), grid);
    SilentProgress quiet;
    const auto agreement = [&](const LidarCopyRule* rule, const std::string& name) {
      const fs::path out = fs::path(tmp_.path().toStdString()) / name;
      const size_t written = write_lidar_copy(DataSource{sequence_, std::nullopt, std::nullopt}, rule, grid, out, quiet);
      if (written != data.size()) throw Error("the copy wrote " + std::to_string(written) + " scans");
      size_t agree = 0;
      for (size_t i = 0; i < data.size(); ++i) {
        const std::vector<float> lidar = data.lidar_input(i);
        const std::vector<uint8_t> truth = data.labels_of(i);
        const auto pred = read_occupancy(out / (layout::frame_name(data.sequence_of(i).frame(data.scan_of(i))) + ".npy"),
                                         OccupancyFormat::WildOcc, grid, Ontology::default_ontology()).labels();
        for (size_t v = 0; v < pred.size(); ++v) {
          const bool hit = lidar[v] > 0;
          if (!hit && pred[v] != kEmpty) throw Error(name + ": a voxel no sweep hit is occupied");
          if (hit && !rule && pred[v] != Ontology::default_ontology().find_occupancy("grass")->id)
            throw Error(name + ": a hit voxel of the untrained copy is not grass");
          agree += hit && pred[v] == truth[v];
        }
      }
      return agree;
    };
    const DataSource train{sequence_, labels_, std::nullopt};
    const LidarCopyRule by_height = learn_lidar_copy_rule({train}, grid, 0, 1, quiet);
    const LidarCopyRule by_height_and_intensity = learn_lidar_copy_rule({train}, grid, 0, 8, quiet);
    QCOMPARE(by_height_and_intensity.labels.size(), size_t(40) * by_height_and_intensity.bins());
    QVERIFY(by_height_and_intensity.bins() > 1);
    const size_t grass = agreement(nullptr, "copy-grass");
    const size_t height = agreement(&by_height, "copy-height");
    const size_t both = agreement(&by_height_and_intensity, "copy-both");
    qInfo("hit voxels agreeing with the truth: grass %zu, by height %zu, by height and intensity %zu", grass, height, both);
    QVERIFY(height >= grass);
    QVERIFY(both > height);
    QVERIFY_EXCEPTION_THROWN(learn_lidar_copy_rule({DataSource{sequence_, std::nullopt, std::nullopt}}, grid, 0, 8, quiet), Error);
  }

  void depth_completion_fills_holes_and_keeps_the_nearer_surface() {
    std::vector<float> depth(10 * 10, 0.0f);
    depth[5 * 10 + 4] = 10.0f;
    depth[5 * 10 + 6] = 20.0f;
    complete_depth(depth, 10, 10, 58.0);
    QCOMPARE(depth[5 * 10 + 5], 10.0f);  // between the two, the nearer wins
    size_t filled = 0;
    for (float d : depth) filled += d > 0;
    QVERIFY(filled > 30);
  }

  void every_modality_gives_logits_over_the_grid() {
    OffoccConfig c = small_config();
    for (Modality m : {Modality::Lidar, Modality::Camera, Modality::Fusion}) {
      OffoccModel model(c, m);
      model->eval();
      torch::NoGradGuard no_grad;
      const auto dims = c.volume();
      FrameTensors f{torch::zeros({1, 4, 100, 100, 40}), torch::zeros({1, 3, c.image_height, c.image_width}),
                     torch::randint(-1, c.volume_voxels(), {1, c.depth_bins() * c.feature_height() * c.feature_width()}, torch::kLong)};
      ModelInput input{f, {f, f, f}, std::vector<torch::Tensor>(3, torch::arange(c.volume_voxels()).unsqueeze(0))};
      const ModelOutput out = model->forward(input);
      QCOMPARE(out.logits.sizes().vec(), (std::vector<int64_t>{1, 9, 100, 100, 40}));
      QCOMPARE(out.depth_logits.defined(), m != Modality::Lidar);
      const auto& volume = m == Modality::Camera ? out.camera_volume : out.lidar_volume;
      QCOMPARE(volume.sizes().vec(), (std::vector<int64_t>{1, c.voxel_channels, dims[0], dims[1], dims[2]}));
    }
  }

  // The camera model's logits are the ego prior plus the image's correction
  // times camera_correction_gain (docs/offocc.md: at gain 1, 60 steps moved
  // the head's last weights by at most 0.07, too little to outvote a prior
  // several logits deep). Old checkpoints, without the field, keep gain 1.
  void the_camera_correction_is_scaled_by_its_gain() {
    OffoccConfig c = small_config();
    c.temporal = false;
    const FrameTensors f{torch::rand({1, 4, 100, 100, 40}), torch::rand({1, 3, c.image_height, c.image_width}),
                         torch::randint(0, c.volume_voxels(), {1, c.depth_bins() * c.feature_height() * c.feature_width()}, torch::kLong)};
    torch::manual_seed(5);
    OffoccModel unit(c, Modality::Camera);
    c.camera_correction_gain = 4;
    OffoccModel scaled(c, Modality::Camera);
    torch::NoGradGuard no_grad;
    for (auto& item : unit->named_parameters()) {
      if (item.key().rfind("head.", 0) == 0 || item.key() == "ego_prior") item.value().normal_();  // untrained: head 0
      scaled->named_parameters()[item.key()].copy_(item.value());
    }
    for (auto& item : unit->named_buffers()) scaled->named_buffers()[item.key()].copy_(item.value());
    unit->eval();
    scaled->eval();
    const torch::Tensor prior = unit->named_parameters()["ego_prior"];
    const torch::Tensor correction = unit->forward({f, {}, {}}).logits - prior;
    const torch::Tensor scaled_correction = scaled->forward({f, {}, {}}).logits - prior;
    qInfo("correction: mean |.| %.4f at gain 1, %.4f at gain 4", correction.abs().mean().item<double>(),
          scaled_correction.abs().mean().item<double>());
    QVERIFY(correction.abs().mean().item<double>() > 0.1);
    QVERIFY(torch::allclose(scaled_correction, 4 * correction, 1e-4, 1e-3));
    QCOMPARE(OffoccConfig::from_json(c.to_json()).camera_correction_gain, 4.0);
    auto old = nlohmann::json::parse(c.to_json());
    old.erase("camera_correction_gain");
    QCOMPARE(OffoccConfig::from_json(old.dump()).camera_correction_gain, 1.0);
    old["camera_correction_gain"] = 0;
    QVERIFY_EXCEPTION_THROWN(OffoccConfig::from_json(old.dump()), std::invalid_argument);
  }

  void the_losses_reward_the_right_answer() {
    const auto labels = torch::randint(0, 3, {1, 4, 4, 4}, torch::kLong);
    const auto right = torch::one_hot(labels, 3).permute({0, 4, 1, 2, 3}).to(torch::kFloat) * 20;
    const auto wrong = torch::one_hot((labels + 1) % 3, 3).permute({0, 4, 1, 2, 3}).to(torch::kFloat) * 20;
    QVERIFY(lovasz_softmax(right, labels).item<double>() < 1e-3);
    QVERIFY(lovasz_softmax(wrong, labels).item<double>() > 0.9);
    // Depth: logits peaked on the target's bin beat logits peaked elsewhere.
    auto near = torch::full({1, 28, 1, 1}, -10.0), far = near.clone();
    near.index_put_({0, 4, 0, 0}, 10.0);  // bin 4: 10–12 m
    far.index_put_({0, 20, 0, 0}, 10.0);
    const auto target = torch::full({1, 1, 1}, 11.0);
    QVERIFY(depth_kl_loss(near, target, 2.0, 2.0).item<double>() < depth_kl_loss(far, target, 2.0, 2.0).item<double>());
    const auto v = torch::randn({1, 8, 3, 3, 3});
    const auto mask = torch::ones({1, 3, 3, 3}, torch::kBool);
    QVERIFY(distillation_loss(v, v, mask).item<double>() < 1e-5);
    QVERIFY(distillation_loss(v, -v, mask).item<double>() > 1.99);
    QCOMPARE(occupied_mask(torch::zeros({1, 4, 4, 4}, torch::kLong), 2).sum().item<int64_t>(), int64_t(0));
  }

  // The ego prior (camera-only trivial baseline): its training IoU is what
  // wildocc eval scores its grid at on the training labels, no threshold of
  // another 1/64 step scores higher, and each occupied voxel takes the label
  // most frequent there.
  void the_ego_prior_is_the_best_fixed_grid_of_the_training_labels() {
    const GridSpec grid = GridSpec::paper_default();
    const DataSource train{sequence_, labels_, std::nullopt};
    SilentProgress quiet;
    const EgoPrior prior = learn_ego_prior({train}, grid, 0, quiet);
    QVERIFY(prior.threshold > 0 && prior.threshold < 1);
    const fs::path out = fs::path(tmp_.path().toStdString()) / "prior";
    QCOMPARE(write_ego_prior(train, prior, grid, out), size_t(6));
    EvalOptions options;
    options.grid = grid;
    const double scored = evaluate_folders(labels_, out, options, Ontology::default_ontology(), quiet).matrix.geometry_iou();
    qInfo("ego prior: threshold %.3f, training IoU %.2f (eval %.2f)", prior.threshold, 100 * prior.train_iou, 100 * scored);
    QVERIFY(scored > 0.05);
    QVERIFY2(std::abs(scored - prior.train_iou) < 1e-9, qPrintable(QString("%1 vs %2").arg(scored).arg(prior.train_iou)));
    // Brute force over the six scans' labels.
    const OffoccDataset data({train}, small_config(), grid);
    std::vector<std::vector<uint8_t>> labels;
    for (size_t i = 0; i < data.size(); ++i) labels.push_back(data.labels_of(i));
    const auto iou_at = [&](double threshold) {
      uint64_t tp = 0, fp = 0, fn = 0;
      for (size_t v = 0; v < labels[0].size(); ++v) {
        size_t occupied = 0;
        for (const auto& l : labels) occupied += l[v] != kEmpty;
        const bool predicted = occupied > 0 && occupied >= threshold * labels.size();
        tp += predicted ? occupied : 0;
        fp += predicted ? labels.size() - occupied : 0;
        fn += predicted ? 0 : occupied;
      }
      return double(tp) / double(tp + fp + fn);
    };
    for (int step = 1; step < 64; ++step) QVERIFY(iou_at(step / 64.0) <= prior.train_iou + 1e-12);
    for (size_t v = 0; v < prior.labels.size(); v += 97) {
      std::map<uint8_t, int> count;
      for (const auto& l : labels)
        if (l[v] != kEmpty) ++count[l[v]];
      if (prior.labels[v] == kEmpty) continue;
      for (const auto& [label, n] : count) QVERIFY(n <= count[prior.labels[v]]);
    }
  }

  // The camera model's start (issue 13: it learned to predict all empty):
  // untrained, its logits are the ego prior's offsets, so it predicts the
  // prior's grid whatever the image shows.
  void an_untrained_camera_model_predicts_the_ego_prior() {
    const GridSpec grid = GridSpec::paper_default();
    const DataSource train{sequence_, labels_, std::nullopt};
    SilentProgress quiet;
    const EgoPrior prior = learn_ego_prior({train}, grid, 0, quiet);
    TrainOptions o = untrained_camera_run("camera-start");
    o.calibrate = false;  // the prior's own threshold (the next test calibrates)
    train_offocc(o, quiet);
    const fs::path out = fs::path(tmp_.path().toStdString()) / "camera-start-pred";
    QCOMPARE(infer_offocc(o.out, DataSource{unseen_, std::nullopt, std::nullopt}, out, quiet, 2).scans, size_t(6));
    for (const char* scan : {"000000.npy", "000004.npy"}) {
      const OccupancyGrid predicted = read_occupancy(out / scan, OccupancyFormat::WildOcc, grid, Ontology::default_ontology());
      size_t occupied = 0, same_occupied = 0, predicted_occupied = 0, predicted_where_the_prior_is = 0;
      for (size_t v = 0; v < predicted.size(); ++v) {
        const bool p = predicted.labels()[v] != kEmpty, q = prior.labels[v] != kEmpty;
        predicted_occupied += p;
        predicted_where_the_prior_is += p && q;
        occupied += q;
        same_occupied += q && predicted.labels()[v] == prior.labels[v];
      }
      qInfo("%s: %zu of the prior's %zu occupied voxels alike; %zu predicted occupied, %zu of them where the prior is",
            scan, same_occupied, occupied, predicted_occupied, predicted_where_the_prior_is);
      QVERIFY(occupied > 1000);
      // Not every one: a voxel whose scans saw several classes leans to empty
      // (the argmax weighs each class against empty, the prior their sum).
      QVERIFY(same_occupied > 0.95 * double(occupied));
      QVERIFY(predicted_where_the_prior_is > 0.99 * double(predicted_occupied));
    }
    // A camera run from before the prior, resumed by this build (whose default
    // has it): it goes on with the architecture it was saved with.
    TrainOptions old = o;
    old.config.camera_ego_prior = false;
    old.out = fs::path(tmp_.path().toStdString()) / "camera-without-prior";
    train_offocc(old, quiet);
    old.config.camera_ego_prior = true;
    old.config.epochs = 2;
    old.resume = true;
    QCOMPARE(train_offocc(old, quiet).epochs.size(), size_t(2));
    QVERIFY(!nlohmann::json::parse(test::read_bytes(old.out / "checkpoint.json"))["config"]["camera_ego_prior"].get<bool>());
  }

  // The camera's depth starts as the training scans' per-pixel depth
  // distribution (docs/offocc.md): the untrained model's depth term on those
  // scans is far below that of the same network without the start (its depth
  // near uniform). With camera_learn_depth off training leaves that depth as
  // it is; with it on, a step moves it.
  void an_untrained_camera_model_starts_at_the_training_depths() {
    const DataSource train{sequence_, labels_, std::nullopt};
    SilentProgress quiet;
    const auto depth_term = [&](const TrainOptions& o) { return score_offocc(o.out, {train}, quiet, 0, 2).depth_loss; };
    TrainOptions o = untrained_camera_run("camera-depth-start");
    o.config.camera_depth_prior = true;
    train_offocc(o, quiet);
    TrainOptions blind = untrained_camera_run("camera-depth-uniform");
    blind.config.camera_depth_prior = false;
    blind.config.camera_learn_depth = true;
    train_offocc(blind, quiet);
    const double with_prior = depth_term(o), without = depth_term(blind);
    qInfo("depth term on the training scans: %.4f with the start, %.4f without", with_prior, without);
    QVERIFY(without > 1.0);
    QVERIFY(with_prior < 0.6 * without);
    for (const bool learn : {false, true}) {
      TrainOptions step = untrained_camera_run(learn ? "camera-depth-learned" : "camera-depth-kept");
      step.config.lr = 1e-2;
      step.config.camera_depth_prior = true;
      step.config.camera_learn_depth = learn;
      train_offocc(step, quiet);
      const double after = depth_term(step);
      qInfo("learn depth %d: %.6f after one step", learn, after);
      QCOMPARE(std::abs(after - with_prior) > 1e-4, learn);
    }
  }

  // After each epoch the camera model's decision bias is chosen again on the
  // training scans (the trained model over-predicted occupancy, docs/
  // offocc.md). On the untrained model (the prior) the best bias can only
  // match or beat the prior's threshold on those scans: seen failing with
  // the sweep keeping the worst bias.
  void the_camera_decision_bias_is_calibrated_on_the_training_scans() {
    const GridSpec grid = GridSpec::paper_default();
    const DataSource train{sequence_, labels_, std::nullopt};
    SilentProgress quiet;
    const EgoPrior prior = learn_ego_prior({train}, grid, 0, quiet);
    const TrainOptions o = untrained_camera_run("camera-calibrated");
    train_offocc(o, quiet);
    const HeldOutScores on_train = score_offocc(o.out, {train}, quiet, 0, 2);
    qInfo("training IoU: the prior's threshold %.4f, the calibrated bias %.4f", prior.train_iou, on_train.iou);
    QVERIFY(prior.train_iou > 0.05);
    QVERIFY(on_train.iou >= prior.train_iou - 1e-3);
  }

  // Trained on one world, scored on another it never saw (issue 13): the
  // held-out loss falls by a margin that the same network with its head
  // zeroed misses, so the check fails for a model that does not learn. The
  // LiDAR skip starts at the plain copy here (learned_copy_start off): the
  // learned-copy start is already near the loss 24 steps reach (untrained
  // 0.1075, trained 0.1008, head zeroed 0.1038), too close to tell a learning
  // network from a broken one; its own check follows.
  void training_lowers_the_loss_and_writes_a_checkpoint() {
    TrainOptions o;
    o.config = small_config();
    o.config.epochs = 8;
    o.config.temporal = false;
    o.config.lr = 3e-3;
    o.config.learned_copy_start = false;
    o.modality = 0;
    o.train = {DataSource{sequence_, labels_, std::nullopt}};
    o.val = {DataSource{unseen_, unseen_labels_, std::nullopt}};
    o.out = fs::path(tmp_.path().toStdString()) / "ckpt";
    o.threads = 2;
    SilentProgress quiet;
    const TrainReport r = train_offocc(o, quiet);
    QCOMPARE(r.epochs.size(), size_t(8));
    QCOMPARE(r.initial_val.scans, size_t(6));
    qInfo("training loss %.3f -> %.3f", r.epochs.front().loss, r.epochs.back().loss);
    // Eight passes over six scans: the loss falls clearly (seen: ×0.82 after six epochs, ×0.88 after four).
    QVERIFY2(r.epochs.back().loss < 0.9 * r.epochs.front().loss,
             qPrintable(QString("%1 → %2").arg(r.epochs.front().loss).arg(r.epochs.back().loss)));
    const HeldOutScores trained = score_offocc(o.out, o.val, quiet, 0, 2);
    QCOMPARE(trained.loss, r.epochs.back().val_loss);
    const HeldOutScores zeroed = score_offocc(with_zeroed_head(o.out, o.config), o.val, quiet, 0, 2);
    qInfo("held-out loss: untrained %.4f, trained %.4f, head zeroed %.4f; IoU %.2f / %.2f / %.2f, mIoU %.2f / %.2f / %.2f",
          r.initial_val.loss, trained.loss, zeroed.loss, 100 * r.initial_val.iou, 100 * trained.iou, 100 * zeroed.iou,
          100 * r.initial_val.miou, 100 * trained.miou, 100 * zeroed.miou);
    QVERIFY2(learned_on_held_out(trained, r.initial_val), "the trained model did not improve on held-out data");
    QVERIFY2(!learned_on_held_out(zeroed, r.initial_val), "the check passes a model whose head is zeroed");
    {
      // The default start: the untrained network is the copy labelled by height, far better on the unseen
      // world than the plain copy start (seen: held-out loss 0.1075 against 1.118, mIoU 12.2 against 1.0).
      TrainOptions learned = o;
      learned.config.learned_copy_start = true;
      learned.config.epochs = 0;
      learned.out = o.out.string() + "-learned-start";
      const HeldOutScores start = train_offocc(learned, quiet).initial_val;
      qInfo("untrained, learned-copy start: held-out loss %.4f, mIoU %.2f", start.loss, 100 * start.miou);
      QVERIFY(start.loss < 0.5 * r.initial_val.loss);
      QVERIFY(start.miou > r.initial_val.miou + 0.05);
    }
    for (const char* file : {"model.pt", "optimizer.pt", "checkpoint.json", "log.csv", "curves.png"}) QVERIFY(fs::exists(o.out / file));
    // The checkpoint predicts in the ground truth's format.
    const fs::path out = fs::path(tmp_.path().toStdString()) / "pred";
    QCOMPARE(infer_offocc(o.out, DataSource{sequence_, std::nullopt, std::nullopt}, out, quiet, 2).scans, size_t(6));
    QVERIFY(fs::exists(out / "000005.npy"));
    // A full disk while the next epoch's checkpoint is written: a clear
    // error, the previous checkpoint whole, and no temporary left behind.
    const std::string model_before = test::read_bytes(o.out / "model.pt"), meta_before = test::read_bytes(o.out / "checkpoint.json");
    o.config.epochs = 9;
    o.resume = true;
    qputenv("WILDOCC_FAIL_WRITES", "model.pt");
    WILDOCC_EXPECT_DATA_ERROR(train_offocc(o, quiet), "No space left on device");
    qunsetenv("WILDOCC_FAIL_WRITES");
    QVERIFY(test::read_bytes(o.out / "model.pt") == model_before && test::read_bytes(o.out / "checkpoint.json") == meta_before);
    for (const auto& entry : fs::directory_iterator(o.out))
      QVERIFY2(entry.path().filename().string().find(".tmp") == std::string::npos, entry.path().c_str());
    // Full at optimizer.pt, model.pt already written (issue 12): the three files stay one set, the previous epoch's.
    qputenv("WILDOCC_FAIL_WRITES", "optimizer.pt");
    WILDOCC_EXPECT_DATA_ERROR(train_offocc(o, quiet), "No space left on device");
    qunsetenv("WILDOCC_FAIL_WRITES");
    QVERIFY(test::read_bytes(o.out / "model.pt") == model_before && test::read_bytes(o.out / "checkpoint.json") == meta_before);
    for (const auto& entry : fs::directory_iterator(o.out)) {
      const std::string name = entry.path().filename().string();
      QVERIFY2(name.find(".tmp") == std::string::npos && name.find(".next") == std::string::npos, entry.path().c_str());
    }
    // Resume continues from the saved epoch.
    QCOMPARE(train_offocc(o, quiet).epochs.size(), size_t(9));
    // Stopped between the commit and the renames: checkpoint.json vouches for model.pt.next, which the
    // resumed run moves into place; a model.pt changed behind checkpoint.json's back is refused.
    const auto meta9 = nlohmann::json::parse(test::read_bytes(o.out / "checkpoint.json"));
    const fs::path pending = pending_checkpoint_file(o.out, "model.pt");
    fs::rename(o.out / "model.pt", pending);
    test::write_bytes(o.out / "model.pt", model_before);
    QCOMPARE(committed_checkpoint_file(o.out, "model.pt", meta9), pending);
    QCOMPARE(infer_offocc(o.out, DataSource{sequence_, std::nullopt, std::nullopt}, out, quiet, 2).scans, size_t(6));
    o.config.epochs = 10;
    QCOMPARE(train_offocc(o, quiet).epochs.size(), size_t(10));
    QVERIFY(!fs::exists(pending));
    test::write_bytes(o.out / "model.pt", model_before);
    WILDOCC_EXPECT_DATA_ERROR(infer_offocc(o.out, DataSource{sequence_, std::nullopt, std::nullopt}, out, quiet, 2),
                              "is not the file checkpoint.json records");
  }

  // Weights that do not fit checkpoint.json's config (fuzz_checkpoint_json,
  // F13: num_classes 9 → 4 loaded, and the first forward threw
  // std::runtime_error from LibTorch) are refused with the file's name.
  void a_checkpoint_whose_weights_do_not_fit_its_config_is_refused() {
    const fs::path dir = fs::path(tmp_.path().toStdString()) / "ckpt_misfit";
    fs::create_directories(dir);
    OffoccConfig c = small_config();
    c.temporal = false;
    OffoccModel model(c, Modality::Lidar);
    torch::save(model, (dir / "model.pt").string());
    c.num_classes = 4;
    const nlohmann::json meta = {{"config", nlohmann::json::parse(c.to_json())}, {"modality", "lidar"}, {"epoch", 1}};
    test::write_bytes(dir / "checkpoint.json", meta.dump());
    SilentProgress quiet;
    try {
      WILDOCC_EXPECT_DATA_ERROR(infer_offocc(dir, DataSource{sequence_, std::nullopt, std::nullopt}, dir / "pred", quiet, 1),
                                "model.pt: holds the weights of another network than checkpoint.json's config");
    } catch (const std::exception& e) {  // what escaped before: LibTorch's error from the forward
      QFAIL((std::string("not a DataError: ") + e.what()).c_str());
    }
  }

  // MODEL.json's sizes are whole numbers within bounds, checked before the
  // model is loaded (fuzz_torchscript_json: an image 5 pixels wide had no
  // depth target, and OpenCV threw from a worker thread).
  void a_torchscript_model_json_with_bad_sizes_is_refused() {
    const fs::path dir = fs::path(tmp_.path().toStdString()) / "ts_bad";
    fs::create_directories(dir);
    test::write_bytes(dir / "model.pt", "not read: MODEL.json is checked first");
    SilentProgress quiet;
    for (const std::string json : {"{\"image_height\": 96, \"image_width\": 5}", "{\"image_height\": 1e300}",
                                   "{\"image_width\": 96.5}", "{\"sweeps\": 0}"}) {
      test::write_bytes(dir / "model.json", json);
      try {
        infer_torchscript(dir / "model.pt", DataSource{sequence_, std::nullopt, std::nullopt}, dir / "pred", quiet, 1);
        QFAIL(("accepted: " + json).c_str());
      } catch (const DataError& e) {
        QVERIFY2(std::string(e.what()).find("model.json") != std::string::npos, e.what());
      }
    }
  }

  void runs_a_torchscript_model_exported_by_python() {
    const std::string python = test::python_with_numpy();
    if (python.empty() || std::system((python + " -c 'import torch' 2>/dev/null").c_str()) != 0)
      QFAIL("Debian's python3-torch is missing: the TorchScript contract test exports its model with it "
            "(it is in packaging/debian-packages.txt; packaging/install-deps.sh installs it)");
    const fs::path dir = fs::path(tmp_.path().toStdString()) / "ts";
    fs::create_directories(dir);
    // A model that says "occupied, grass" wherever the LiDAR saw a point: the contract's channel 0.
    const std::string script =
        "import torch\n"
        "class M(torch.nn.Module):\n"
        "    def forward(self, lidar, image):\n"
        "        occ = lidar[:, 0:1]\n"
        "        return torch.cat([1 - occ, occ, torch.zeros_like(occ)], 1) + 0 * image.mean()\n"
        "torch.jit.script(M()).save('" + (dir / "model.pt").string() + "')\n"
        "open('" + (dir / "model.json").string() + "', 'w').write('{\"image_height\": 64, \"image_width\": 96, \"sweeps\": 1}')\n";
    const fs::path py = dir / "export.py";
    std::ofstream(py) << script;
    QCOMPARE(std::system((python + " " + py.string()).c_str()), 0);
    SilentProgress quiet;
    const fs::path out = dir / "pred";
    QCOMPARE(infer_torchscript(dir / "model.pt", DataSource{sequence_, std::nullopt, std::nullopt}, out, quiet, 2).scans, size_t(6));
    OffoccConfig one_sweep;
    one_sweep.sweeps = 1;
    one_sweep.image_height = 64;
    one_sweep.image_width = 96;
    const OffoccDataset data({DataSource{sequence_, std::nullopt, std::nullopt}}, one_sweep, GridSpec::paper_default());
    const OffoccSample s = data.get(2, false);
    const OccupancyGrid predicted = read_occupancy(out / "000002.npy", OccupancyFormat::WildOcc, GridSpec::paper_default(),
                                                   Ontology::default_ontology());
    for (size_t v = 0; v < predicted.size(); ++v) QCOMPARE(predicted.labels()[v], uint8_t(s.current.lidar[v] > 0 ? 1 : 0));
  }
};

QTEST_GUILESS_MAIN(TestOffocc)
#include "test_offocc.moc"
