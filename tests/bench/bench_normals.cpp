// Prints how far the pipeline's normals are from the synthetic world's true
// surface normals, and what each costs: the k-NN plane fit over the
// aggregated window (GtConfig normals: knn) against the range-image fit of
// each scan (range_image). A world is synthesized in WORK (kept for reruns).
//   bench_normals WORK [SCANS]      (default 100 scans, the small preset)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/pipeline/aggregate.h"
#include "core/pipeline/range_normals.h"
#include "core/pipeline/reconstruct.h"
#include "core/rellis/sequence.h"
#include "core/synth/scene.h"
#include "core/synth/synth_sequence.h"
#include "core/synth/trajectory.h"

using namespace wildocc;
namespace fs = std::filesystem;

namespace {
double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct AngleStats {
  std::vector<double> degrees;
  size_t flipped = 0, missing = 0;
  void print(const char* what, double seconds) {
    std::sort(degrees.begin(), degrees.end());
    const auto at = [&](double q) { return degrees[static_cast<size_t>(q * static_cast<double>(degrees.size() - 1))]; };
    size_t over30 = 0;
    for (double d : degrees) over30 += d > 30;
    std::printf("%-12s %7.2f s  median %5.1f°  p90 %5.1f°  > 30°: %5.1f %%  facing away: %5.2f %%  none (fallback): %5.2f %%\n",
                what, seconds, at(0.5), at(0.9), 100.0 * over30 / degrees.size(), 100.0 * flipped / degrees.size(),
                100.0 * missing / (degrees.size() + missing));
  }
};
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_normals WORK [SCANS]\n");
    return 2;
  }
  const fs::path work = argv[1];
  synth::SynthConfig config = synth::SynthConfig::preset("small");
  config.scans = argc > 2 ? std::stoi(argv[2]) : 100;
  config.image_every = 0;
  const fs::path sequence = work / config.sequence_name;
  SilentProgress quiet;
  if (!fs::exists(sequence / "synth.yaml")) synth::synthesize(work, config, Ontology::default_ontology(), quiet);
  synth::SceneConfig scene_config = config.scene;
  scene_config.seed = config.seed;
  scene_config.trail_length = synth::trail_length_for(config.scans, config.trajectory);
  const synth::Scene scene = synth::Scene::generate(scene_config);

  const Sequence seq = Sequence::open(sequence);
  GtConfig gt;
  const AggregatedCloud cloud = aggregate_window(seq, 0, seq.size(), gt, quiet);
  std::printf("%zu scans, %zu aggregated points (thinned)\n", seq.size(), cloud.size());

  auto t = std::chrono::steady_clock::now();
  const std::vector<Eigen::Vector3d> knn = plane_normals(cloud.points, static_cast<size_t>(gt.normal_k));
  const double knn_seconds = seconds_since(t);
  t = std::chrono::steady_clock::now();
  const std::vector<Eigen::Vector3f> range = window_range_normals(seq, cloud);
  const double range_seconds = seconds_since(t);
  // What the pipeline runs: the k-NN fit for the points the range image left.
  t = std::chrono::steady_clock::now();
  std::vector<size_t> left;
  for (size_t i = 0; i < cloud.size(); ++i)
    if (range[i].squaredNorm() < 0.5f) left.push_back(i);
  plane_normals(cloud.points, static_cast<size_t>(gt.normal_k), &left);
  const double fallback_seconds = seconds_since(t);

  // The true normal where the point's own ray meets a solid surface (foliage
  // has none); the estimates oriented toward the sensor as the pipeline does.
  AngleStats knn_stats, range_stats, combined_stats;
  size_t compared = 0;
  for (size_t i = 0; i < cloud.size(); i += 7) {
    const Eigen::Vector3d origin = cloud.sensor_origin(i).cast<double>(), p = cloud.points[i].cast<double>();
    const double distance = (p - origin).norm();
    const auto hit = scene.intersect(origin, (p - origin) / distance, distance + 1.0, nullptr, nullptr);
    if (!hit || std::abs(hit->t - distance) > 0.1) continue;
    if (hit->object >= 0 && scene.objects()[static_cast<size_t>(hit->object)].extinction > 0) continue;
    Eigen::Vector3d truth = hit->normal.normalized();
    if (truth.dot(origin - p) < 0) truth = -truth;
    ++compared;
    auto score = [&](Eigen::Vector3d n, AngleStats& stats) {
      if (n.squaredNorm() < 0.5) {
        ++stats.missing;
        return;
      }
      n.normalize();
      if (n.dot(origin - p) < 0) n = -n;  // oriented toward the sensor
      if (n.dot(truth) < 0) ++stats.flipped;
      stats.degrees.push_back(std::acos(std::min(1.0, std::abs(n.dot(truth)))) * 180 / M_PI);
    };
    score(knn[i], knn_stats);
    score(range[i].cast<double>(), range_stats);
    score(range[i].squaredNorm() > 0.5f ? range[i].cast<double>() : knn[i], combined_stats);
  }
  std::printf("angle to the true normal, %zu points on solid surfaces (every 7th):\n", compared);
  knn_stats.print("knn k=50", knn_seconds);
  range_stats.print("range image", range_seconds);
  combined_stats.print("range + knn", range_seconds + fallback_seconds);
  return 0;
}
