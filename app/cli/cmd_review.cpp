#include <cstdio>

#include "app/cli/commands.h"
#include "core/common/atomic_file.h"
#include "core/common/error.h"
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

}  // namespace wildocc::cli
