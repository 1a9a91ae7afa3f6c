#include <cstdio>

#include "app/cli/commands.h"
#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/editing/prelabel.h"
#include "core/editing/review_campaign.h"

namespace wildocc::cli {

namespace {
struct ReviewOptions {
  std::filesystem::path labels;
  double percent = 5;
  uint64_t seed = 0;
  std::optional<std::filesystem::path> csv;
};
}  // namespace

// `wildocc review sample|report LABELS`: the campaign's spot checks and its
// report (core/editing/review_campaign.h; docs/label-editing.md).
void add_review(CLI::App& app) {
  auto* cmd = app.add_subcommand("review", "A review campaign over a labels folder: spot-check samples, and the report of "
                                           "accepted / rejected scans (docs/label-editing.md)");
  cmd->require_subcommand(1);
  auto o = std::make_shared<ReviewOptions>();
  auto* sample = cmd->add_subcommand("sample", "print a reproducible sample of the folder's scans, spread over the sequence "
                                               "(the same seed gives the same scans)");
  sample->add_option("labels", o->labels, "labels folder")->required()->check(CLI::ExistingDirectory);
  sample->add_option("--percent", o->percent, "share of the scans, in percent (default 5)")->check(CLI::Range(0.001, 100.0));
  sample->add_option("--seed", o->seed, "random seed (default 0)");
  sample->callback([o] {
    for (const std::string& stem : review_sample(labels_folder_stems(o->labels), o->percent, o->seed)) std::printf("%s\n", stem.c_str());
  });
  auto* report = cmd->add_subcommand("report", "one row per scan (status, reviewer, when, comment, voxels changed by hand and "
                                               "from accepted predictions, the review queue's marks, per-scan scores) and a summary");
  report->add_option("labels", o->labels, "labels folder")->required()->check(CLI::ExistingDirectory);
  report->add_option("--csv", o->csv, "write the rows as CSV (else printed)");
  report->callback([o] {
    const std::vector<ReviewRow> rows = review_rows(o->labels);
    if (o->csv) write_file_atomically(*o->csv, review_report_csv(rows));
    else std::fputs(review_report_csv(rows).c_str(), stdout);
    std::fputs(review_summary(rows).c_str(), o->csv ? stdout : stderr);
  });
}

// `wildocc prelabel LABELS --from PRED` (core/editing/prelabel.h).
void add_prelabel(CLI::App& app) {
  struct Options {
    std::filesystem::path labels, from;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("prelabel", "fill a labels folder's empty voxels the LiDAR never saw (outside mask_lidar) with a "
                                             "model's prediction; observed and hand-edited voxels are never changed");
  cmd->add_option("labels", o->labels, "labels folder (generate's, with its masks)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--from", o->from, "folder of predictions (wildocc infer --out), paired by stem")->required()->check(CLI::ExistingDirectory);
  cmd->callback([o] {
    const PrelabelReport r = prelabel_folder(o->labels, o->from);
    std::printf("%zu scans with a prediction, %zu changed: %llu voxels filled from the prediction (provenance: accepted "
                "prediction); kept as they were: %llu the LiDAR saw, %llu edited by hand\n",
                r.scans, r.scans_changed, static_cast<unsigned long long>(r.voxels_filled),
                static_cast<unsigned long long>(r.kept_observed), static_cast<unsigned long long>(r.kept_hand));
    for (const std::string& why : r.skipped) std::printf("skipped %s\n", why.c_str());
    if (r.scans == 0) throw Error("prelabel: no scan of " + o->labels.string() + " has a prediction in " + o->from.string());
  });
}

}  // namespace wildocc::cli
