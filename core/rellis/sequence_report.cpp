#include "core/rellis/sequence_report.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <mutex>

#include "core/common/error.h"
#include "core/common/progress.h"
#include "core/rellis/sequence.h"

namespace wildocc {

SequenceReport inspect_sequence(const Sequence& seq, Progress& progress, const std::vector<size_t>& only) {
  std::vector<size_t> scans = only;
  if (scans.empty())
    for (size_t i = 0; i < seq.size(); ++i) scans.push_back(i);
  SequenceReport report;
  report.scans = scans.size();
  for (size_t i : scans) report.images += seq.image_path(i).has_value();
  report.labelled = seq.has_labels();
  report.trajectory_length = trajectory_length(seq.poses());
  report.problems = seq.problems();
  std::mutex mutex;
  std::atomic<size_t> done{0};
  std::atomic<bool> stop{false};
  progress.begin("inspect " + seq.name(), scans.size());
  tbb::parallel_for(size_t{0}, scans.size(), [&](size_t n) {
    if (stop) return;
    const size_t i = scans[n];
    try {
      const Scan scan = seq.load_scan(i);
      std::map<uint16_t, size_t> histogram;
      for (uint16_t label : scan.labels) ++histogram[label];
      std::lock_guard lock(mutex);
      report.records += scan.record_count;
      report.points += scan.points.size();
      for (const auto& [id, count] : histogram) report.class_histogram[id] += count;
    } catch (const DataError& e) {
      std::lock_guard lock(mutex);
      report.problems.push_back(e.what());
    }
    const size_t finished = ++done;
    std::lock_guard lock(mutex);
    if (progress.cancelled()) stop = true;
    progress.advance(finished);
  });
  progress.end();
  if (stop) throw Cancelled();
  return report;
}

}  // namespace wildocc
