// Prints how long reading a binary PLY and PCD cloud of N points takes with
// the project's readers (read_point_cloud) and with PCL's loaders, which they
// replaced (docs/reliability.md): both parse into memory, ours also converts
// to a PointCloud.
//   bench_cloud_io [POINTS]   (default 5,000,000)
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/formats/cloud_io.h"

using namespace wildocc;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

template <typename Read>
double best_of_3(Read&& read) {
  double best = 1e30;
  for (int i = 0; i < 3; ++i) {
    const auto t0 = Clock::now();
    read();
    best = std::min(best, ms_since(t0));
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  const size_t n = argc > 1 ? std::stoul(argv[1]) : 5'000'000;
  const fs::path dir = fs::temp_directory_path() / "wildocc-bench-cloud-io";
  fs::create_directories(dir);
  PointCloud cloud;
  for (size_t i = 0; i < n; ++i) {
    cloud.positions.push_back({0.01f * static_cast<float>(i % 1000), 0.02f * static_cast<float>(i / 1000), 1.0f});
    cloud.intensity.push_back(0.5f);
    cloud.labels.push_back(static_cast<uint16_t>(i % 20));
    cloud.colors.push_back({static_cast<uint8_t>(i), 7, 9});
  }
  for (const char* name : {"cloud.ply", "cloud.pcd"}) {
    const fs::path file = dir / name;
    write_point_cloud(file, cloud);
    const bool pcd = file.extension() == ".pcd";
    size_t read = 0;
    const double ours = best_of_3([&] { read = read_point_cloud(file).size(); });
    const double pcl = best_of_3([&] {
      pcl::PCLPointCloud2 raw;
      pcd ? pcl::io::loadPCDFile(file.string(), raw) : pcl::io::loadPLYFile(file.string(), raw);
    });
    std::printf("%s, %zu points, %.0f MB: read_point_cloud %.0f ms, PCL's loader %.0f ms (best of 3)\n", name, read,
                static_cast<double>(fs::file_size(file)) / 1e6, ours, pcl);
  }
  fs::remove_all(dir);
  return 0;
}
