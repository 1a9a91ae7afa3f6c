#include "tests/support/test_support.h"

#include <unistd.h>

#include <QCoreApplication>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/common/folder_lock.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"
#include "core/rellis/poses.h"
#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence_writer.h"
#include "core/synth/synth_sequence.h"

namespace wildocc::test {
namespace fs = std::filesystem;

void write_small_sequence(const fs::path& root, int scans, int records) {
  SequenceWriter writer(root);
  Poses poses;
  const uint16_t classes[3] = {3, 4, 19};
  for (int s = 0; s < scans; ++s) {
    std::vector<LidarPoint> points(static_cast<size_t>(records));
    std::vector<uint16_t> labels(static_cast<size_t>(records), 0);
    for (int r = 0; r < records; ++r) {
      if (r % 3 == 0) continue;  // a missing return
      points[static_cast<size_t>(r)] = {1.0f + r, 0.5f * s, -0.25f, 0.01f};
      labels[static_cast<size_t>(r)] = classes[r % 3];
    }
    writer.write_scan(static_cast<uint32_t>(s), points, labels);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(0.2 * s, 0, 0);
    poses.push_back(pose);
  }
  writer.write_poses(poses);
  // A complete sequence has its calibration; tests remove what they test the absence of.
  Calibration calibration;
  calibration.camera = CameraModel::rellis();
  calibration.camera_to_lidar = default_camera_to_lidar();
  writer.write_calibration(calibration);
}

void write_bytes(const fs::path& file, const std::string& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << bytes;
}

std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path synthesize_plot(const fs::path& root, int scans, int image_width, int image_height, std::optional<unsigned> seed) {
  synth::SynthConfig config = synth::SynthConfig::preset("plot");
  config.scans = scans;
  if (seed) config.seed = *seed;
  config.lidar.columns = 1024;
  config.image_every = image_width > 0 ? 1 : 0;
  if (image_width > 0) {
    config.image_width = image_width;
    config.image_height = image_height;
  }
  SilentProgress quiet;
  synth::synthesize(root, config, Ontology::default_ontology(), quiet);
  return root / config.sequence_name;
}

fs::path labels_from_truth(const fs::path& sequence, const fs::path& out) {
  fs::create_directories(out);
  const Sequence s = Sequence::open(sequence);
  const GridSpec grid = GridSpec::paper_default();
  for (size_t i = 0; i < s.size(); ++i) {
    const std::string stem = layout::frame_name(s.frame(i));
    write_occupancy(out / (stem + ".npy"),
                    read_occupancy(sequence / synth::kTruthDir / (stem + ".npz"), OccupancyFormat::Occ3D, grid, s.ontology()),
                    OccupancyFormat::WildOcc, grid, s.ontology());
  }
  record_labels_folder(out, OccupancyFormat::WildOcc, grid);
  return out;
}

double resident_mb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e6;
}

fs::path synthesize_release(const fs::path& out, int sequences, int scans, int image_width, int image_height) {
  synth::SynthConfig config = synth::SynthConfig::preset("plot");
  config.scans = scans;
  config.lidar.columns = 1024;
  config.image_width = image_width;
  config.image_height = image_height;
  SilentProgress quiet;
  synth::synthesize_release(out, config, sequences, Ontology::default_ontology(), quiet);
  return out / synth::kReleaseRoot;
}

ProcessResult run_process(const QString& program, const QStringList& args, const QStringList& without) {
  QProcess p;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  for (const QString& name : without) env.remove(name);
  p.setProcessEnvironment(env);
  p.setProcessChannelMode(QProcess::MergedChannels);
  p.start(program, args);
  if (!p.waitForFinished(-1)) return {-1, "did not finish"};
  return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -2, QString::fromUtf8(p.readAll())};
}

void hold_lock_if_asked(int argc, char** argv) {
  if (argc != 3 || std::string(argv[1]) != "--hold-lock") return;
  const FolderLock lock = FolderLock::acquire(argv[2], "wildocc generate");
  std::printf("held\n");
  std::fflush(stdout);
  for (;;) ::pause();
}

std::unique_ptr<QProcess> start_lock_holder(const fs::path& dir) {
  auto holder = std::make_unique<QProcess>();
  holder->setProcessChannelMode(QProcess::ForwardedErrorChannel);
  holder->start(QCoreApplication::applicationFilePath(), {"--hold-lock", QString::fromStdString(dir.string())});
  if (!holder->waitForReadyRead(-1) || holder->readLine().trimmed() != "held")
    throw std::runtime_error("the lock holder did not start: is hold_lock_if_asked called in this test's main?");
  return holder;
}

std::string python_with_numpy() {
  const std::string python = "/usr/bin/python3";
  if (!fs::exists(python)) return {};
  return std::system((python + " -c 'import numpy' 2>/dev/null").c_str()) == 0 ? python : std::string();
}

}  // namespace wildocc::test
