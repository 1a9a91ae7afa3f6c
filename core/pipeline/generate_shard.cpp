#include "core/pipeline/generate_shard.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/folder_lock.h"
#include "core/editing/edited_labels.h"
#include "core/pipeline/generate_manifest.h"
#include "core/pipeline/scan_record.h"
#include "core/pipeline/window_blocks.h"
#include "core/rellis/dataset.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
// The cost model, fitted to windows measured on the 2-core VM with the
// default config (cells 0.15 / 0.08 m by size, the trees' own mesh; issue 14),
// 131,072-record scans of world 101, one sitting (2026-12-24, e9f6990;
// docs/cluster.md, "The plan's estimates"), seconds a window without masks:
//   80 x 1 window 12.6   100 x 4 windows 14.3 each   200 x 2 windows 22.7 each   400 x 1 window 41.9
// The Poisson solves dominate and their octrees follow the window's surface at
// the set cells, so the time grows with the scans (least squares: 5.0 s + 0.092 s
// a scan, within 0.7 s of each); it was a saturating term while the depths were
// fixed (the paper's 8 / 10), whose octree a few million points filled.
constexpr double kSecondsPerWindow = 5.0;
constexpr double kSecondsPerScan = 0.092;
// The memory base covers the next window's scans read ahead beside the
// current window (the later 100-scan windows peaked 0.1 GB above the first).
constexpr double kBaseMemoryGb = 0.50;
constexpr double kMemoryGbAt13M = 0.28;  // above the base, growing as the square root of the points
constexpr size_t kBytesPerRawPoint = 16;  // KITTI .bin: x, y, z, intensity as float32
// The masks (issue 36): world 101's 400-scan window (52.4 M records, 24.2 M rays) took 9.5 s more
// wall with masks than without on 2 cores (54.7 against 45.3 s, the mean of three runs each, their
// traversal begun ahead on idle-class threads: docs/ground-truth-pipeline.md); 19 s before that.
// Windows of 80–400 scans measured again (2026-12-24): 0.17–0.23 µs a record.
constexpr double kMaskSecondsPerRawPoint = 9.5 / 52.4e6;

std::optional<size_t> env_number(const char* name) {
  const char* text = std::getenv(name);
  if (!text || !*text) return std::nullopt;
  char* end = nullptr;
  const unsigned long long value = std::strtoull(text, &end, 10);
  if (*end != '\0') throw Error(std::string(name) + "='" + text + "' is not a whole number");
  return static_cast<size_t>(value);
}

double estimated_raw_points(const Sequence& seq, size_t first, size_t last) {
  double points = 0;
  for (size_t i = first; i < last; ++i) {
    std::error_code ec;
    const auto bytes = fs::file_size(seq.scan_path(i), ec);
    if (!ec) points += static_cast<double>(bytes / kBytesPerRawPoint);
  }
  return points;
}

// Largest first to the least loaded part, ties by plan order: the same parts on every machine.
void assign_shards(RunPlan& plan) {
  std::vector<size_t> order(plan.windows.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return plan.windows[a].seconds > plan.windows[b].seconds; });
  std::vector<double> load(plan.shards, 0.0);
  for (size_t w : order) {
    const size_t lightest = static_cast<size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    plan.windows[w].shard = lightest;
    load[lightest] += plan.windows[w].seconds;
  }
}

std::string window_key(const std::string& sequence, size_t first) { return sequence + "/" + std::to_string(first); }

nlohmann::json plan_json(const RunPlan& plan) {
  nlohmann::json windows = nlohmann::json::array();
  for (const auto& w : plan.windows)
    windows.push_back({{"sequence", w.sequence}, {"sequence_root", w.sequence_root.string()}, {"first_scan", w.first},
                       {"last_scan", w.last}, {"frames", w.frames}, {"shard", w.shard}});
  return windows;
}

fs::path part_file(const fs::path& out, const Shard& shard) { return out / "parts" / (shard.name() + ".json"); }

fs::path sequence_folder(const fs::path& out, const std::string& sequence) { return sequence.empty() ? out : out / sequence; }

bool scan_is_done(const fs::path& folder, uint32_t frame, const std::string& hash) {
  if (fs::exists(provenance_path(folder, frame))) return true;  // hand-edited: never regenerated
  const std::string name = layout::frame_name(frame);
  return read_scan_record(folder / (name + ".npy"), folder / (name + "_vote.npz"), hash).state == ScanState::Done;
}

nlohmann::json read_json_file(const fs::path& file) {
  try {
    return nlohmann::json::parse(read_file(file));
  } catch (const nlohmann::json::exception& e) {
    throw DataError(file, std::string("not a part manifest: ") + e.what());
  }
}

// The sibling parts' lock names the part; the folder's shared holder says "wildocc generate".
std::string part_program(const Shard& shard) {
  return "wildocc generate --shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count);
}
}  // namespace

std::string Shard::name() const {
  char text[64];
  std::snprintf(text, sizeof text, "part-%04zu-of-%04zu", index, count);
  return text;
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard shard;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    size_t used = 0;
    shard.index = std::stoul(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("index");
    const std::string count = text.substr(slash + 1);
    shard.count = std::stoul(count, &used);
    if (used != count.size()) throw std::invalid_argument("count");
  } catch (const std::exception&) {
    throw Error("--shard '" + text + "': expected I/N, e.g. 0/4 for the first of four parts");
  }
  if (shard.count == 0 || shard.index >= shard.count)
    throw Error("--shard '" + text + "': the part index must be 0 to N-1 of N >= 1 parts");
  return shard;
}

std::optional<Shard> shard_from_environment() {
  const auto id = env_number("SLURM_ARRAY_TASK_ID");
  const auto count = env_number("SLURM_ARRAY_TASK_COUNT");
  if (!id || !count) return std::nullopt;
  const size_t min = env_number("SLURM_ARRAY_TASK_MIN").value_or(0);
  if (*id < min || *id - min >= *count)
    throw Error("SLURM_ARRAY_TASK_ID " + std::to_string(*id) + " is outside an array of " + std::to_string(*count) +
                " tasks from " + std::to_string(min) + ": submit a contiguous array (--array=0-" +
                std::to_string(*count - 1) + ")");
  return Shard{*id - min, *count};
}

double estimated_window_seconds(size_t scans) {
  return kSecondsPerWindow + static_cast<double>(scans) * kSecondsPerScan;
}
double estimated_mask_seconds(double raw_points) { return kMaskSecondsPerRawPoint * std::max(0.0, raw_points); }
double estimated_window_memory_gb(double raw_points) {
  return kBaseMemoryGb + kMemoryGbAt13M * std::sqrt(std::max(0.0, raw_points) / 13.1e6);
}

double RunPlan::seconds() const {
  double total = 0;
  for (const auto& w : windows) total += w.seconds;
  return total;
}
double RunPlan::shard_seconds(size_t shard) const {
  double total = 0;
  for (const auto& w : windows)
    if (w.shard == shard) total += w.seconds;
  return total;
}
double RunPlan::peak_memory_gb() const {
  double peak = 0;
  for (const auto& w : windows) peak = std::max(peak, w.memory_gb);
  return peak;
}

RunPlan plan_run(const DatasetSelection& d, const GtConfig& c, const Ontology& ontology, size_t shards) {
  c.check();
  if (shards == 0) throw Error("a run has at least one part");
  RunPlan plan;
  plan.shards = shards;
  const auto window = static_cast<size_t>(c.window);
  for (size_t s = 0; s < d.sequences.size(); ++s) {
    const Sequence seq = d.open(s, ontology);
    const std::vector<size_t> selected = d.scans_of(s, seq);
    const std::set<size_t> chosen(selected.begin(), selected.end());
    for (const WindowBlock& block : window_blocks(seq.size(), window)) {
      PlannedWindow w;
      w.sequence = d.whole_root ? d.sequences[s].name : "";
      w.sequence_root = seq.root();
      w.first = block.first;
      w.last = block.last;
      for (size_t i = w.first; i < w.last; ++i)
        if (chosen.count(i)) w.frames.push_back(seq.frame(i));
      if (w.frames.empty()) continue;  // a split can leave a window with nothing to write
      w.raw_points = estimated_raw_points(seq, w.first, w.last);
      w.seconds =
          estimated_window_seconds(w.frames.size()) + (c.masks ? estimated_mask_seconds(w.raw_points) : 0.0);
      w.memory_gb = estimated_window_memory_gb(w.raw_points);
      plan.windows.push_back(std::move(w));
    }
  }
  if (plan.windows.empty()) throw DataError(d.root, "the selection has no scans to generate");
  assign_shards(plan);
  return plan;
}

ShardReport generate_shard(const DatasetSelection& d, const fs::path& out, const GtConfig& c, const Ontology& ontology,
                           Shard shard, Progress& progress, OnConfigChange on_change, const std::string& command) {
  const auto start = std::chrono::steady_clock::now();
  const RunPlan plan = plan_run(d, c, ontology, shard.count);
  if (on_change == OnConfigChange::Refuse)  // every part refuses alike, before any work
    for (size_t s = 0; s < d.sequences.size(); ++s)
      refuse_other_config(d.open(s, ontology), sequence_folder(out, d.whole_root ? d.sequences[s].name : ""), c,
                          d.sequences[s].frames);
  fs::create_directories(out / "parts");
  const FolderLock part_lock = FolderLock::acquire(out, part_program(shard), LockMode::Exclusive, shard.name());
  const std::string hash = c.hash(ontology);
  const fs::path record = part_file(out, shard);

  nlohmann::json part = {{"tool", "wildocc generate"}, {"version", kGenerateVersion}, {"input", d.text},
                         {"whole_root", d.whole_root}, {"root", d.root.string()}, {"shard", shard.index},
                         {"shards", shard.count}, {"config_hash", hash}, {"config", nlohmann::json::parse(c.to_json())},
                         {"command", command}, {"plan", plan_json(plan)}, {"windows", nlohmann::json::object()},
                         {"state", "running"}};
  // A resumed part keeps the windows it finished before (they are skipped now).
  if (fs::exists(record)) {
    try {
      const auto before = nlohmann::json::parse(read_file(record));
      if (before.value("config_hash", "") == hash) part["windows"] = before.at("windows");
    } catch (const std::exception&) {
    }
  }
  write_file_atomically(record, part.dump(1));

  ShardReport report;
  std::map<size_t, std::set<size_t>> firsts_by_sequence;
  for (const auto& w : plan.windows) {
    if (w.shard != shard.index) continue;
    ++report.windows_planned;
    for (size_t s = 0; s < d.sequences.size(); ++s)
      if ((d.whole_root ? d.sequences[s].name : "") == w.sequence) firsts_by_sequence[s].insert(w.first);
  }
  for (const auto& [s, firsts] : firsts_by_sequence) {
    const Sequence seq = d.open(s, ontology);
    const std::string name = d.whole_root ? d.sequences[s].name : "";
    GenerateScope scope;
    scope.frames = d.sequences[s].frames;
    scope.windows = firsts;
    scope.on_change = on_change;
    scope.part = true;
    scope.on_window = [&](const WindowReport& w) {
      part["windows"][window_key(name, w.first)] = window_entry(w, hash);
      write_file_atomically(record, part.dump(1));
    };
    const GenerateReport g = generate_ground_truth(seq, sequence_folder(out, name), c, progress, scope);
    report.scans_written += g.scans_written;
    report.scans_skipped += g.scans_skipped;
    report.windows.insert(report.windows.end(), g.windows.begin(), g.windows.end());
  }
  report.windows_done = report.windows_planned;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  part["state"] = "done";
  part["seconds"] = report.seconds;
  write_file_atomically(record, part.dump(1));
  return report;
}

namespace {
struct PartSet {
  std::vector<nlohmann::json> parts;  // by shard index, null where none was found
  nlohmann::json first;               // any part found: the plan, config and command come from it
};

PartSet read_parts(const fs::path& out) {
  const fs::path folder = out / "parts";
  if (!fs::is_directory(folder)) throw DataError(out, "holds no parts of a sharded run (no parts/ folder)");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().extension() == ".json" && entry.path().filename().string().rfind("part-", 0) == 0)
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw DataError(folder, "holds no part manifests (part-I-of-N.json)");
  PartSet set;
  for (const auto& file : files) {
    nlohmann::json part = read_json_file(file);
    try {
      if (set.first.is_null()) {
        set.first = part;
        set.parts.assign(part.at("shards").get<size_t>(), nlohmann::json());
      }
      if (part.at("config_hash") != set.first.at("config_hash") || part.at("plan") != set.first.at("plan"))
        throw DataError(file, "is a part of another run (config " + part.at("config_hash").get<std::string>() + ", " +
                                  std::to_string(part.at("shards").get<size_t>()) + " parts) than " +
                                  files.front().filename().string() + " (config " +
                                  set.first.at("config_hash").get<std::string>() + "): remove the stale parts");
      const size_t index = part.at("shard").get<size_t>();
      if (index >= set.parts.size()) throw DataError(file, "names part " + std::to_string(index) + " of a run of " +
                                                               std::to_string(set.parts.size()));
      set.parts[index] = std::move(part);
    } catch (const nlohmann::json::exception& e) {
      throw DataError(file, std::string("not a part manifest: ") + e.what());
    }
  }
  return set;
}

// ", never started", ", still running (pid 12 on node3)", or "" for a part that stopped.
std::string part_state(const fs::path& out, const PartSet& set, size_t shard) {
  if (set.parts[shard].is_null()) return ", never started";
  const Shard part{shard, set.parts.size()};
  if (const auto holder = FolderLock::holder_of(out, part.name())) return ", still running: " + holder->describe();
  return set.parts[shard].value("state", "") == "done" ? ", finished" : ", stopped before the end";
}

std::string redo_command(const nlohmann::json& any_part, size_t index, size_t count) {
  return any_part.value("command", std::string("wildocc generate ...")) + " --shard " + std::to_string(index) + "/" +
         std::to_string(count);
}

// What a killed part left of its atomic writes (TARGET.tmp-HOST-PID-RANDOM-N,
// never renamed into place); called with the folder held exclusively, so no writer
// is alive to own them.
void remove_abandoned_temporaries(const fs::path& folder) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec))
    if (entry.is_regular_file() && entry.path().filename().string().find(".tmp-") != std::string::npos)
      fs::remove(entry.path(), ec);
}

// The sequence manifests, as a whole run writes them, and the run's for a dataset root.
void write_merged_manifests(const fs::path& out, const PartSet& set) {
  const auto& first = set.first;
  const std::string hash = first.at("config_hash");
  std::map<std::string, std::map<size_t, nlohmann::json>> windows;  // by sequence, then first scan
  std::map<std::string, std::pair<fs::path, size_t>> scans;         // sequence root, selected scans
  for (const auto& w : first.at("plan")) {
    const std::string sequence = w.at("sequence");
    scans[sequence].first = w.at("sequence_root").get<std::string>();
    scans[sequence].second += w.at("frames").size();
    windows[sequence];
  }
  for (const auto& part : set.parts)
    for (const auto& [key, entry] : part.at("windows").items()) {
      const std::string sequence = key.substr(0, key.rfind('/'));
      windows[sequence][entry.at("first_scan").get<size_t>()] = entry;
    }
  nlohmann::json sequences = nlohmann::json::array();
  for (auto& [sequence, entries] : windows) {
    SequenceTotals totals;
    for (const auto& [f, e] : entries) {
      totals.scans_written += e.value("scans_written", size_t{0});
      for (const auto& [stage, seconds] : e.at("seconds").items()) totals.seconds += seconds.get<double>();
    }
    const fs::path folder = sequence_folder(out, sequence);
    const FolderLock lock = FolderLock::acquire(folder, "wildocc generate --merge");  // no part may still be writing
    remove_abandoned_temporaries(folder);
    write_sequence_manifest(folder, first.at("config"), hash, scans[sequence].first, totals, entries);
    sequences.push_back({{"name", sequence}, {"folder", sequence}, {"scans_selected", scans[sequence].second},
                         {"scans_written", totals.scans_written}, {"windows", entries.size()}, {"seconds", totals.seconds}});
  }
  if (first.value("whole_root", false))
    write_file_atomically(out / "manifest.json",
                          nlohmann::json{{"tool", "wildocc generate"}, {"input", first.at("input")}, {"root", first.at("root")},
                                         {"config_hash", hash}, {"config", first.at("config")},
                                         {"shards", set.parts.size()}, {"sequences", sequences}}
                              .dump(2));
}
}  // namespace

MergeReport merge_shards(const fs::path& out) {
  const PartSet set = read_parts(out);
  MergeReport report;
  report.shards = set.parts.size();
  const std::string hash = set.first.at("config_hash");
  std::set<size_t> parts_to_redo;
  for (size_t index = 0; index < set.parts.size(); ++index) {
    if (!set.parts[index].is_null()) ++report.parts_found;
  }
  for (const auto& w : set.first.at("plan")) {
    const std::string sequence = w.at("sequence");
    const fs::path folder = sequence_folder(out, sequence);
    size_t done = 0;
    const auto& frames = w.at("frames");
    for (const auto& frame : frames) done += scan_is_done(folder, frame.get<uint32_t>(), hash);
    ++report.windows;
    report.scans += frames.size();
    report.scans_done += done;
    if (done == frames.size()) {
      ++report.windows_complete;
      continue;
    }
    const size_t shard = w.at("shard");
    parts_to_redo.insert(shard);
    report.missing.push_back((sequence.empty() ? std::string() : "sequence " + sequence + " ") + "window " +
                             std::to_string(w.at("first_scan").get<size_t>()) + "-" +
                             std::to_string(w.at("last_scan").get<size_t>() - 1) + " (part " + std::to_string(shard) +
                             " of " + std::to_string(report.shards) + part_state(out, set, shard) +
                             "): " + std::to_string(frames.size() - done) + " of " + std::to_string(frames.size()) +
                             " scans not done");
  }
  for (size_t shard : parts_to_redo) report.redo_commands.push_back(redo_command(set.first, shard, report.shards));
  if (!report.complete()) return report;
  PartSet complete = set;
  for (auto& part : complete.parts)
    if (part.is_null()) part = nlohmann::json{{"windows", nlohmann::json::object()}};
  write_merged_manifests(out, complete);
  return report;
}

}  // namespace wildocc
