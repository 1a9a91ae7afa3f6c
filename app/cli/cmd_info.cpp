#include <cstdio>

#include "app/cli/commands.h"
#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/ontology/ontology.h"
#include "core/rellis/sequence.h"
#include "core/rellis/sequence_report.h"

namespace wildocc::cli {

namespace {
struct InfoOptions {
  std::filesystem::path sequence;
  std::optional<std::filesystem::path> ontology;
  bool quiet = false;
};

void print_report(const Sequence& seq, const SequenceReport& r) {
  std::printf("sequence     %s\n", seq.root().c_str());
  std::printf("scans        %zu\n", r.scans);
  std::printf("records      %zu (%.0f per scan)\n", r.records, r.scans ? double(r.records) / r.scans : 0.0);
  std::printf("points       %zu (%.0f per scan, %.1f %% of records are returns)\n", r.points,
              r.scans ? double(r.points) / r.scans : 0.0, r.records ? 100.0 * r.points / r.records : 0.0);
  std::printf("images       %zu\n", r.images);
  std::printf("labels       %s\n", r.labelled ? "yes" : "no");
  std::printf("trajectory   %.1f m\n", r.trajectory_length);
  const auto& cam = seq.calibration().camera;
  std::printf("camera       fx %.1f fy %.1f cx %.1f cy %.1f%s\n", cam.fx, cam.fy, cam.cx, cam.cy,
              seq.calibration().has_camera_info ? "" : " (RELLIS default: no camera_info.txt)");
  if (!r.class_histogram.empty()) {
    std::printf("\n%6s  %-10s %12s %7s\n", "id", "class", "points", "share");
    for (const auto& [id, count] : r.class_histogram) {
      const RawClass* cls = seq.ontology().find_raw(id);
      std::printf("%6u  %-10s %12zu %6.2f%%\n", id, cls ? cls->name.c_str() : "?", count, 100.0 * count / r.points);
    }
  }
  std::printf("\n%zu problem%s\n", r.problems.size(), r.problems.size() == 1 ? "" : "s");
  for (const auto& p : r.problems) std::printf("  - %s\n", p.c_str());
}

void run(const InfoOptions& o) {
  const Sequence seq = Sequence::open(o.sequence, ontology_from(o.ontology));
  TerminalProgress progress(!o.quiet);
  const SequenceReport report = inspect_sequence(seq, progress);
  print_report(seq, report);
  if (!report.problems.empty()) throw Error(std::to_string(report.problems.size()) + " problem(s) in " + o.sequence.string());
}
}  // namespace

void add_info(CLI::App& app) {
  auto o = std::make_shared<InfoOptions>();
  auto* cmd = app.add_subcommand("info", "Summarize a RELLIS-3D sequence and list every problem found in it");
  cmd->add_option("SEQ", o->sequence, "sequence folder (holds os1_cloud_node_kitti_bin/, poses.txt, ...)")->required();
  cmd->add_option("--ontology", o->ontology, "ontology YAML (default: built-in RELLIS-3D)")->check(CLI::ExistingFile);
  cmd->add_flag("-q,--quiet", o->quiet, "no progress bar");
  cmd->callback([o] { run(*o); });
}

}  // namespace wildocc::cli
