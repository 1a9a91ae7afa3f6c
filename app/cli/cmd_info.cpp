#include <cstdio>

#include "app/cli/commands.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/rellis/dataset.h"
#include "core/rellis/sequence.h"
#include "core/rellis/sequence_report.h"

namespace wildocc::cli {

namespace {
struct InfoOptions {
  std::string input;
  std::vector<std::filesystem::path> calib_roots;
  std::optional<std::filesystem::path> ontology;
  bool quiet = false;
};

// "camera_info ← Rellis-3D/00000/camera_info.txt" lines: where each value came from.
void print_calibration(const Sequence& seq) {
  const Calibration& c = seq.calibration();
  const auto source = [&](const char* key, const char* fallback) {
    auto it = c.sources.find(key);
    return it == c.sources.end() ? std::string(fallback) : it->second.string();
  };
  std::printf("calibration\n");
  std::printf("  intrinsics  %s\n", source("camera_info", "MISSING").c_str());
  if (c.has_camera_info)
    std::printf("              fx %.1f fy %.1f cx %.1f cy %.1f, %d×%d\n", c.camera.fx, c.camera.fy, c.camera.cx,
                c.camera.cy, c.camera.width, c.camera.height);
  std::printf("  distortion  %s\n", source("camera_distortion", "RELLIS-3D release's values (its tools hard-code them)").c_str());
  std::printf("  camera→os1  %s\n", source("camera_to_lidar", "MISSING").c_str());
  std::printf("  vel→os1     %s\n", source("velodyne_to_lidar", "not found (unused)").c_str());
  std::printf("  calib.txt   %s\n", source("kitti_calib", "not found (unused)").c_str());
  if (!c.camera_ready()) std::printf("  camera      unusable: %s\n", c.camera_missing().c_str());
}

void print_report(const Sequence& seq, const SequenceReport& r) {
  std::printf("sequence     %s\n", seq.root().c_str());
  std::printf("scans        %zu\n", r.scans);
  std::printf("records      %zu (%.0f per scan)\n", r.records, r.scans ? double(r.records) / r.scans : 0.0);
  std::printf("points       %zu (%.0f per scan, %.1f %% of records are returns)\n", r.points,
              r.scans ? double(r.points) / r.scans : 0.0, r.records ? 100.0 * r.points / r.records : 0.0);
  std::printf("images       %zu\n", r.images);
  std::printf("labels       %s\n", r.labelled ? "yes" : "no");
  std::printf("trajectory   %.1f m\n", r.trajectory_length);
  print_calibration(seq);
  if (!r.class_histogram.empty()) {
    std::printf("\n%6s  %-10s %12s %7s\n", "id", "class", "points", "share");
    for (const auto& [id, count] : r.class_histogram) {
      const RawClass* cls = seq.ontology().find_raw(id);
      std::printf("%6u  %-10s %12zu %6.2f%%\n", id, cls ? cls->name.c_str() : "?", count, 100.0 * count / r.points);
    }
  }
  for (const auto& n : seq.notes()) std::printf("note: %s\n", n.c_str());
  std::printf("\n%zu problem%s\n", r.problems.size(), r.problems.size() == 1 ? "" : "s");
  for (const auto& p : r.problems) std::printf("  - %s\n", p.c_str());
}

struct RootRow {
  std::string name;
  SequenceReport report;
  std::string intrinsics = "?", extrinsics = "?";  // "sequence", "Rellis_3D/", "MISSING"
};

// Which folder a calibration value came from, in a word for the table.
std::string source_word(const Sequence& seq, const char* key) {
  const auto it = seq.calibration().sources.find(key);
  if (it == seq.calibration().sources.end()) return "MISSING";
  const auto folder = it->second.parent_path();
  return folder == seq.root() ? "sequence" : folder.parent_path().filename().string() + "/";
}

void print_root(const DatasetSelection& d, const std::vector<RootRow>& rows) {
  std::printf("dataset root %s%s\n\n", d.root.c_str(),
              d.split_file ? (" (split " + d.split_file->string() + ")").c_str() : "");
  std::printf("%-10s %7s %12s %7s %7s %10s  %-12s %-12s %8s\n", "sequence", "scans", "points", "images", "labels",
              "trajectory", "intrinsics", "extrinsics", "problems");
  SequenceReport total;
  size_t problems = 0;
  for (const auto& row : rows) {
    const auto& r = row.report;
    std::printf("%-10s %7zu %12zu %7zu %7s %8.1f m  %-12s %-12s %8zu\n", row.name.c_str(), r.scans, r.points, r.images,
                r.labelled ? "yes" : "no", r.trajectory_length, row.intrinsics.c_str(), row.extrinsics.c_str(),
                r.problems.size());
    total.scans += r.scans;
    total.points += r.points;
    total.images += r.images;
    total.trajectory_length += r.trajectory_length;
    problems += r.problems.size();
  }
  std::printf("%-10s %7zu %12zu %7zu %7s %8.1f m  %-12s %-12s %8zu\n", "total", total.scans, total.points, total.images,
              "", total.trajectory_length, "", "", problems);
  for (const auto& row : rows) {
    if (row.report.problems.empty()) continue;
    std::printf("\n%s:\n", row.name.c_str());
    for (const auto& p : row.report.problems) std::printf("  - %s\n", p.c_str());
  }
}

void run(const InfoOptions& o) {
  const DatasetSelection d = select_dataset(o.input, {o.calib_roots});
  const Ontology& ontology = ontology_from(o.ontology);
  TerminalProgress progress(!o.quiet);
  if (!d.whole_root && !d.split_file) {
    const Sequence seq = d.open(0, ontology);
    const SequenceReport report = inspect_sequence(seq, progress);
    print_report(seq, report);
    if (!report.problems.empty()) throw Error(std::to_string(report.problems.size()) + " problem(s) in " + o.input);
    return;
  }
  std::vector<RootRow> rows;
  size_t problems = 0;
  for (size_t i = 0; i < d.sequences.size(); ++i) {
    RootRow row{d.sequences[i].name, {}};
    try {
      const Sequence seq = d.open(i, ontology);
      row.report = inspect_sequence(seq, progress, d.scans_of(i, seq));
      row.intrinsics = source_word(seq, "camera_info");
      row.extrinsics = source_word(seq, "camera_to_lidar");
    } catch (const DataError& e) {
      row.report.problems.push_back(e.what());  // one sequence that cannot be opened does not hide the others
    }
    problems += row.report.problems.size();
    rows.push_back(std::move(row));
  }
  print_root(d, rows);
  if (problems > 0) throw Error(std::to_string(problems) + " problem(s) in " + o.input);
}
}  // namespace

void add_info(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand("info", "Summarize a RELLIS-3D sequence or dataset root and list every problem found in it");
  cmd->add_option("INPUT", o->input, "sequence folder, dataset root (a folder of sequences), either [@split]")->required();
  cmd->add_option("--calib-root", o->calib_roots, "also look for calibration in DIR/<seq>/ (repeatable)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--ontology", o->ontology, "ontology YAML (default: built-in RELLIS-3D)")->check(CLI::ExistingFile);
  cmd->add_flag("-q,--quiet", o->quiet, "no progress bar");
  cmd->callback([o] { run(*o); });
}

}  // namespace wildocc::cli
