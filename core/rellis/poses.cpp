#include "core/rellis/poses.h"

#include <cstdio>
#include <sstream>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/rigid.h"
#include "core/rellis/text_numbers.h"

namespace wildocc {

Poses read_poses(const std::filesystem::path& file) {
  const std::string text = read_file(file);
  Poses poses;
  size_t start = 0;
  int line_number = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    ++line_number;
    const std::string_view line(text.data() + start, end - start);
    start = end + 1;
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    std::vector<double> v;
    try {
      v = parse_numbers(line, file);
    } catch (const DataError& e) {
      throw DataError(file, "line " + std::to_string(line_number) + ": " + e.problem());
    }
    if (v.size() != 12)
      throw DataError(file, "line " + std::to_string(line_number) + ": expected 12 numbers (3×4 [R|t]), found " +
                                std::to_string(v.size()));
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) pose.matrix()(r, c) = v[static_cast<size_t>(r * 4 + c)];
    if (const auto problem = rotation_problem(pose.linear()))
      throw DataError(file, "line " + std::to_string(line_number) + ": the pose's rotation is " + *problem);
    poses.push_back(pose);
  }
  return poses;
}

void write_poses(const std::filesystem::path& file, const Poses& poses, bool final_newline) {
  std::string out;
  out.reserve(poses.size() * 160);
  char buf[64];
  for (const auto& pose : poses) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) {
        std::snprintf(buf, sizeof buf, "%s%.9e", (r || c) ? " " : "", pose.matrix()(r, c));
        out += buf;
      }
    out += '\n';
  }
  if (!final_newline && !out.empty()) out.pop_back();
  write_file_atomically(file, out);
}

double trajectory_length(const Poses& poses) {
  double length = 0;
  for (size_t i = 1; i < poses.size(); ++i) length += (poses[i].translation() - poses[i - 1].translation()).norm();
  return length;
}

}  // namespace wildocc
