// Prints how long opening a 4,000-scan sequence takes (lazy: listing, poses,
// calibration) and how long reading one 131,072-record scan with labels takes.
//   bench_rellis_io [WORK_DIR] [SCANS]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/rellis/sequence.h"
#include "core/rellis/sequence_writer.h"

using namespace wildocc;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

static double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

int main(int argc, char** argv) {
  const fs::path dir = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "wildocc-bench-io";
  const int scans = argc > 2 ? std::stoi(argv[2]) : 4000;
  constexpr size_t kRecords = 64 * 2048;
  if (!fs::exists(dir / "poses.txt")) {
    std::printf("writing %d scans of %zu records to %s ...\n", scans, kRecords, dir.c_str());
    SequenceWriter writer(dir);
    std::vector<LidarPoint> records(kRecords);
    std::vector<uint16_t> labels(kRecords, 3);
    for (size_t r = 0; r < kRecords; ++r)
      if (r % 5 != 0) records[r] = {1.0f + r % 97, 0.5f, -1.0f, 0.01f};  // 20 % zero records
    Poses poses(static_cast<size_t>(scans), Eigen::Isometry3d::Identity());
    // Scans share one file's content; only the first few are distinct files on disk.
    writer.write_scan(0, records, labels);
    for (int s = 1; s < scans; ++s) {
      const std::string name = std::to_string(1000000 + s).substr(1);
      fs::create_hard_link(dir / "os1_cloud_node_kitti_bin/000000.bin", dir / ("os1_cloud_node_kitti_bin/" + name + ".bin"));
      fs::create_hard_link(dir / "os1_cloud_node_semantickitti_label_id/000000.label",
                           dir / ("os1_cloud_node_semantickitti_label_id/" + name + ".label"));
    }
    writer.write_poses(poses);
  }
  double best_open = 1e9, best_read = 1e9, best_reuse = 1e9;
  size_t points = 0;
  Scan reused;
  for (int repeat = 0; repeat < 5; ++repeat) {
    auto t0 = Clock::now();
    const Sequence seq = Sequence::open(dir);
    best_open = std::min(best_open, ms_since(t0));
    t0 = Clock::now();
    const Scan scan = seq.load_scan(seq.size() / 2 + static_cast<size_t>(repeat));
    best_read = std::min(best_read, ms_since(t0));
    points = scan.points.size();
    t0 = Clock::now();
    seq.load_scan_into(seq.size() / 3 + static_cast<size_t>(repeat), reused);
    best_reuse = std::min(best_reuse, ms_since(t0));
  }
  std::printf("open sequence of %d scans: %.1f ms (best of 5)\n", scans, best_open);
  std::printf("read one scan (%zu records, %zu returns) with labels: %.2f ms into a new Scan, %.2f ms reusing one (best of 5)\n",
              kRecords, points, best_read, best_reuse);
  return 0;
}
