#include <cstdio>

#include "app/cli/commands.h"
#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/editing/prelabel.h"
#include "core/editing/review_campaign.h"
#include "core/editing/review_merge.h"
#include "core/editing/review_report_html.h"

namespace wildocc::cli {

namespace {
struct ReviewOptions {
  std::filesystem::path labels;
  double percent = 5;
  uint64_t seed = 0;
  std::optional<std::filesystem::path> csv, html;
  std::vector<std::filesystem::path> copies;
  std::optional<std::filesystem::path> prefer, to;
};

// The report page's title: the folder's own name, also for "LABELS/" or ".".
std::string folder_name(const std::filesystem::path& dir) {
  const std::filesystem::path p = std::filesystem::absolute(dir).lexically_normal();
  return (p.has_filename() ? p.filename() : p.parent_path().filename()).string();
}

void print_merge(const ReviewMergeResult& r) {
  uint64_t voxels = 0;
  for (const MergedScan& m : r.merged) {
    voxels += m.voxels;
    std::printf("merged %s from %s: %llu voxels%s%s\n", m.stem.c_str(), m.copy.c_str(),
                static_cast<unsigned long long>(m.voxels), m.settled ? " (preferred over the conflict: " : "",
                m.settled ? (m.settled->why + ")").c_str() : "");
  }
  for (const MergeConflict& c : r.conflicts) std::printf("conflict %s: %s\n", c.stem.c_str(), c.why.c_str());
  for (const std::string& note : r.notes) std::printf("note %s\n", note.c_str());
  std::printf(
      "%zu scans merged (%llu voxels), %zu verdicts and %zu queue marks brought in, "
      "%.1f s of review time added; %zu conflicts\n",
      r.merged.size(), static_cast<unsigned long long>(voxels), r.verdicts, r.marks, r.seconds,
      r.conflicts.size());
}

void add_review_merge(CLI::App& cmd, const std::shared_ptr<ReviewOptions>& o) {
  auto* merge = cmd.add_subcommand(
      "merge",
      "bring offline copies' hand-edited scans and review status into a labels folder; "
      "conflicting scans are listed, not written (exit 1), unless --prefer names the copy that wins");
  merge->add_option("copies", o->copies, "copies of the labels folder (cp -r, or review checkout)")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge->add_option("--into", o->labels, "the labels folder merged into")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge
      ->add_option("--prefer", o->prefer,
                   "the copy whose version is written for conflicting scans it changed")
      ->check(CLI::ExistingDirectory);
  merge->callback([o] {
    const ReviewMergeResult r = merge_review_copies(o->labels, o->copies, o->prefer);
    print_merge(r);
    std::fflush(stdout);  // the listing before the error line, also when both go to one pipe
    if (!r.ok())
      throw Error("review merge: " + std::to_string(r.conflicts.size()) +
                  " conflicting scans left as they were in " + o->labels.string() +
                  " (--prefer COPY writes that copy's version)");
  });
  auto* checkout = cmd.add_subcommand(
      "checkout",
      "copy a labels folder for offline review, recording what each scan holds "
      "(COPY/.wildocc/base.json), so that review merge tells exactly what changed on each side");
  checkout->add_option("labels", o->labels, "labels folder")->required()->check(CLI::ExistingDirectory);
  checkout->add_option("--to", o->to, "the copy: a new or empty folder")->required();
  checkout->callback([o] {
    const CheckoutReport r = checkout_labels(o->labels, *o->to);
    std::printf("%zu scans (%zu files) copied to %s\n", r.scans, r.files, o->to->c_str());
    for (const std::string& file : r.left_out) std::printf("left out %s\n", file.c_str());
  });
}
}  // namespace

// `wildocc review sample|report|checkout|merge`: the campaign's spot checks,
// its report, and offline copies (core/editing/review_campaign.h,
// review_merge.h; docs/label-editing.md).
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
  report->add_option("--csv", o->csv, "write the rows as CSV (else printed, unless --html is given)");
  report->add_option(
      "--html", o->html,
      "write one self-contained HTML page: the summary, a status strip over the sequence, the table");
  report->callback([o] {
    const std::vector<ReviewRow> rows = review_rows(o->labels);
    if (o->csv) write_file_atomically(*o->csv, review_report_csv(rows));
    if (o->html) write_file_atomically(*o->html, review_report_html(rows, folder_name(o->labels)));
    const bool to_files = o->csv || o->html;
    if (!to_files) std::fputs(review_report_csv(rows).c_str(), stdout);
    std::fputs(review_summary(rows).c_str(), to_files ? stdout : stderr);
  });
  add_review_merge(*cmd, o);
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
