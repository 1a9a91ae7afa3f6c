#pragma once
// Sharded `wildocc generate`: a run's windows (every selected window of every
// selected sequence) cut into N deterministic, balanced parts, one per Slurm
// array task or per machine. Windows are independent (each aggregates only its
// own scans), so any sharding writes the same bytes as one whole run.
//   --plan         the windows, their scans, estimated seconds and memory, and the part each falls to
//   --shard I/N    does part I: OUT is held shared with the sibling parts (each writes only its own
//                  windows' files) and OUT/.wildocc/part-I-of-N exclusively; it resumes like a whole
//                  run (scans of this config are skipped) and keeps OUT/parts/part-I-of-N.json: the
//                  whole plan, the command that runs it, and every window it finished
//   --merge OUT    checks every planned scan holds this config's output, then writes the manifests
//                  a whole run writes; or lists what is missing and the commands that redo it
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/pipeline/generate.h"

namespace wildocc {

struct DatasetSelection;
class Ontology;

struct Shard {
  size_t index = 0, count = 1;
  std::string name() const;  // "part-0002-of-0004"
};
// "I/N" with 0 <= I < N; throws Error otherwise.
Shard parse_shard(const std::string& text);
// SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN) of SLURM_ARRAY_TASK_COUNT, when set.
std::optional<Shard> shard_from_environment();

struct PlannedWindow {
  std::string sequence;  // its name; "" for a one-sequence run
  std::filesystem::path sequence_root;
  size_t first = 0, last = 0;    // scan indices [first, last)
  std::vector<uint32_t> frames;  // the selected scans' frame numbers
  double raw_points = 0;         // from the scan files' sizes (invalid returns included)
  double seconds = 0, memory_gb = 0;
  size_t shard = 0;
};

struct RunPlan {
  std::vector<PlannedWindow> windows;  // sequence by sequence, window by window
  size_t shards = 1;
  double seconds() const;                  // all windows, one after another
  double shard_seconds(size_t shard) const;
  double peak_memory_gb() const;           // of the largest window
};

// The cost model behind the estimates, measured on the 2-core VM with the
// default config and 131,072-record scans (docs/cluster.md, "The plan's estimates").
double estimated_window_seconds(size_t scans);
// The masks stage (GtConfig::masks) on top: the window's rays traversed and carried over.
double estimated_mask_seconds(double raw_points);
double estimated_window_memory_gb(double raw_points);

// Deterministic: the same selection, config and N give the same plan on
// every machine (largest window first to the least loaded part, ties by order).
RunPlan plan_run(const DatasetSelection& selection, const GtConfig& config, const Ontology& ontology, size_t shards);

struct ShardReport {
  size_t windows_planned = 0, windows_done = 0;
  size_t scans_written = 0, scans_skipped = 0;
  double seconds = 0;
  std::vector<WindowReport> windows;
};

// `command`: the command line that runs this part, recorded for --merge's redo list.
ShardReport generate_shard(const DatasetSelection& selection, const std::filesystem::path& out, const GtConfig& config,
                           const Ontology& ontology, Shard shard, Progress& progress, OnConfigChange on_change,
                           const std::string& command);

struct MergeReport {
  size_t parts_found = 0, shards = 0;
  size_t windows = 0, windows_complete = 0, scans = 0, scans_done = 0;
  std::vector<std::string> missing;       // "sequence 00000 window 0-399 (part 1 of 4): 12 of 400 scans not done"
  std::vector<std::string> redo_commands;  // one per part with missing work
  bool complete() const { return windows_complete == windows && windows > 0; }
};

// Writes the manifests only when complete; throws DataError when OUT holds no
// parts, or parts of different configs or plans.
MergeReport merge_shards(const std::filesystem::path& out);

}  // namespace wildocc
