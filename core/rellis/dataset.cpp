#include "core/rellis/dataset.h"

#include <algorithm>
#include <charconv>

#include "core/common/error.h"
#include "core/rellis/layout.h"
#include "core/rellis/sequence_writer.h"

namespace wildocc {
namespace fs = std::filesystem;

bool is_sequence_folder(const fs::path& dir) { return fs::is_directory(dir / layout::kScansDir); }

std::vector<fs::path> sequence_folders(const fs::path& root) {
  std::vector<fs::path> folders;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(root, ec))
    if (entry.is_directory() && is_sequence_folder(entry.path())) folders.push_back(entry.path());
  if (ec) throw DataError(root, "cannot list folder: " + ec.message());
  std::sort(folders.begin(), folders.end());
  return folders;
}

namespace {

std::optional<uint32_t> frame_of(const std::string& stem) {
  uint32_t value = 0;
  auto [ptr, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), value);
  if (stem.empty() || ec != std::errc() || ptr != stem.data() + stem.size()) return std::nullopt;
  return value;
}

// "SEQ/os1_cloud_node_kitti_bin/NNNNNN.bin" → (SEQ, frame).
std::optional<std::pair<std::string, uint32_t>> parse_scan_path(const std::string& text) {
  const fs::path p(text);
  std::vector<std::string> parts;
  for (const auto& part : p) parts.push_back(part.string());
  if (parts.size() < 3 || parts[parts.size() - 2] != layout::kScansDir || p.extension() != ".bin") return std::nullopt;
  const auto frame = frame_of(p.stem().string());
  if (!frame) return std::nullopt;
  return std::pair{parts[parts.size() - 3], *frame};
}

}  // namespace

SplitFrames read_split_list(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw DataError(file, "split list does not exist");
  SplitFrames frames;
  for (const SplitEntry& entry : read_split_entries(file)) {
    const auto parsed = parse_scan_path(entry.scan.string());
    if (!parsed)
      throw DataError(file, "line " + std::to_string(entry.line) + ": expected 'SEQ/" + layout::kScansDir +
                                "/NNNNNN.bin …', got '" + entry.scan.string() + "'");
    frames[parsed->first].insert(parsed->second);
  }
  if (frames.empty()) throw DataError(file, "split list names no scans");
  return frames;
}

std::string split_list_name(const std::string& split) {
  if (split == "train" || split == "val" || split == "test") return "pt_" + split + ".lst";
  if (split.ends_with(".lst")) return split;
  throw Error("'" + split + "': a split is train, val, test or a .lst file");
}

Sequence DatasetSelection::open(size_t i, const Ontology& ontology) const {
  return Sequence::open(sequences.at(i).folder, ontology, open_options);
}

std::vector<size_t> DatasetSelection::scans_of(size_t i, const Sequence& sequence) const {
  const SequenceSelection& s = sequences.at(i);
  std::vector<size_t> scans;
  if (!s.frames) {
    scans.resize(sequence.size());
    for (size_t n = 0; n < scans.size(); ++n) scans[n] = n;
    return scans;
  }
  for (uint32_t frame : *s.frames) {
    const auto index = sequence.index_of_frame(frame);
    if (!index)
      throw DataError(split_file.value_or(s.folder), "names frame " + std::to_string(frame) + " of sequence " + s.name +
                                                         ", which has no such scan");
    scans.push_back(*index);
  }
  return scans;
}

DatasetSelection select_dataset(const std::string& text, const SequenceOpenOptions& open_options) {
  DatasetSelection selection;
  selection.text = text;
  selection.open_options = open_options;
  std::string path_text = text, split;
  // A path that itself holds '@' is taken as it is.
  if (const auto at = text.rfind('@'); at != std::string::npos && !fs::exists(text)) {
    path_text = text.substr(0, at);
    split = text.substr(at + 1);
    if (split.empty()) throw Error("'" + text + "': nothing after @ (a split: train, val, test or a .lst file)");
  }
  fs::path input = fs::path(path_text).lexically_normal();
  if (!input.has_filename() && input.has_parent_path()) input = input.parent_path();  // "Rellis-3D/" names Rellis-3D
  if (!fs::is_directory(input))
    throw DataError(input, "sequence folder does not exist (a sequence folder or a dataset root is expected)");
  if (is_sequence_folder(input)) {
    selection.root = fs::absolute(input).lexically_normal().parent_path();
    selection.sequences.push_back({input, fs::absolute(input).lexically_normal().filename().string(), std::nullopt});
  } else {
    selection.whole_root = true;
    selection.root = input;
    for (const fs::path& folder : sequence_folders(input))
      selection.sequences.push_back({folder, folder.filename().string(), std::nullopt});
    if (selection.sequences.empty())
      throw DataError(input, std::string("neither a sequence folder (no ") + layout::kScansDir +
                                 "/) nor a dataset root (no sub-folder holds one)");
  }
  if (split.empty()) return selection;

  const fs::path given(split);
  const fs::path list = (given.is_absolute() || (given.has_parent_path() && fs::exists(given)))
                            ? given
                            : selection.root / split_list_name(split);
  selection.split_file = list;
  const SplitFrames frames = read_split_list(list);
  std::vector<SequenceSelection> kept;
  for (SequenceSelection& s : selection.sequences)
    if (auto it = frames.find(s.name); it != frames.end()) {
      s.frames = it->second;
      kept.push_back(std::move(s));
    }
  if (selection.whole_root)
    for (const auto& [name, f] : frames)
      if (std::none_of(kept.begin(), kept.end(), [&n = name](auto& s) { return s.name == n; }))
        throw DataError(list, "names sequence " + name + ", which " + selection.root.string() + " does not hold");
  if (kept.empty())
    throw DataError(list, "names no scan of " + (selection.whole_root ? selection.root.string()
                                                                      : selection.sequences.front().folder.string()));
  selection.sequences = std::move(kept);
  return selection;
}

}  // namespace wildocc
