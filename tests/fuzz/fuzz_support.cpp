#include "tests/fuzz/fuzz_support.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include "core/rellis/layout.h"
#include "core/rellis/poses.h"
#include "core/rellis/scan.h"

namespace wildocc::fuzz {
namespace fs = std::filesystem;

namespace {
fs::path make_scratch() {
  fs::path base = "/dev/shm";
  std::error_code ec;
  if (!fs::is_directory(base, ec)) {
    const char* tmp = std::getenv("TMPDIR");
    base = tmp && *tmp ? fs::path(tmp) : fs::temp_directory_path();
  }
  const fs::path dir = base / ("wildocc-fuzz-" + std::to_string(::getpid()));
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  return dir;
}

// Removes the scratch folder when the process ends normally (libFuzzer exits
// through exit() after -runs / -max_total_time). A crashing run leaves it; the
// name carries the pid, so the next run does not collide with it.
struct ScratchOwner {
  fs::path dir = make_scratch();
  ~ScratchOwner() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};
}  // namespace

const fs::path& scratch() {
  static ScratchOwner owner;
  return owner.dir;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = scratch() / name;
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  return dir;
}

void write_bytes(const fs::path& file, std::string_view bytes) {
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) std::abort();  // the harness's own failure, not the reader's
}

fs::path write_input(const std::string& name, const uint8_t* data, size_t size) {
  const fs::path file = scratch() / name;
  write_bytes(file, as_view(data, size));
  return file;
}

std::vector<std::optional<std::string>> unpack_parts(std::string_view input, size_t parts) {
  std::vector<std::optional<std::string>> out(parts);
  if (input.empty()) return out;
  const auto present = static_cast<uint8_t>(input[0]);
  size_t at = 1;
  for (size_t n = 0; n < parts && n < 8; ++n) {
    if (!(present & (1u << n))) continue;
    size_t length = 0;
    if (at + 2 <= input.size()) {
      length = static_cast<uint8_t>(input[at]) | (static_cast<size_t>(static_cast<uint8_t>(input[at + 1])) << 8);
      at += 2;
    } else {
      at = input.size();
    }
    const size_t take = std::min(length, input.size() - at);
    out[n] = std::string(input.substr(at, take));
    at += take;
  }
  return out;
}

std::string pack_parts(const std::vector<std::optional<std::string>>& parts) {
  std::string out(1, '\0');
  for (size_t n = 0; n < parts.size() && n < 8; ++n) {
    if (!parts[n]) continue;
    if (parts[n]->size() > 0xFFFF) std::abort();
    out[0] = static_cast<char>(static_cast<uint8_t>(out[0]) | (1u << n));
    out.push_back(static_cast<char>(parts[n]->size() & 0xFF));
    out.push_back(static_cast<char>(parts[n]->size() >> 8));
    out += *parts[n];
  }
  return out;
}

GridSpec small_grid() {
  GridSpec spec = GridSpec::from_range({0.0, -1.0, -0.4, 2.0, 1.0, 0.4}, 0.2);
  return spec;
}

OccupancyGrid small_generated_grid() {
  const GridSpec spec = small_grid();
  OccupancyGrid grid(spec.dims);
  for (int i = 0; i < spec.dims[0]; ++i)
    for (int j = 0; j < spec.dims[1]; ++j)
      for (int k = 0; k < spec.dims[2]; ++k)
        if ((i + 2 * j + 3 * k) % 5 == 0) grid.set(i, j, k, 1);
  return grid;
}

fs::path minimal_sequence(const std::string& name, uint32_t records) {
  const fs::path root = fresh_dir(name);
  std::vector<LidarPoint> points(records);
  for (uint32_t n = 0; n < records; ++n)
    points[n] = n % 4 == 3 ? LidarPoint{} : LidarPoint{1.0f + n, 0.5f * n, -1.0f, 0.25f};
  fs::create_directories(root / layout::kScansDir);
  fs::create_directories(root / layout::kLabelsDir);
  write_scan(root / layout::kScansDir / (layout::frame_name(0) + ".bin"), points);
  write_labels(root / layout::kLabelsDir / (layout::frame_name(0) + ".label"), std::vector<uint16_t>(records, 3));
  write_poses(root / layout::kPoses, Poses(1, Eigen::Isometry3d::Identity()));
  return root;
}

}  // namespace wildocc::fuzz
