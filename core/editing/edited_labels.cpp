#include "core/editing/edited_labels.h"

#include <algorithm>
#include <cstring>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/fnv1a.h"
#include "core/formats/npz.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr char kJournalMagic[8] = {'W', 'O', 'J', 'O', 'U', 'R', 'N', '1'};

template <typename T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

template <typename T>
T take(const std::string& in, size_t& at, const fs::path& file) {
  if (at + sizeof(T) > in.size()) throw DataError(file, "journal is truncated");
  T value;
  std::memcpy(&value, in.data() + at, sizeof value);
  at += sizeof value;
  return value;
}
}  // namespace

fs::path edited_path(const fs::path& dir, uint32_t frame) { return dir / (layout::frame_name(frame) + ".npy"); }
fs::path automatic_path(const fs::path& dir, uint32_t frame) { return dir / (layout::frame_name(frame) + ".auto.npy"); }
fs::path provenance_path(const fs::path& dir, uint32_t frame) { return dir / (layout::frame_name(frame) + "_provenance.npz"); }
fs::path journal_path(const fs::path& dir, uint32_t frame) { return dir / ".journal" / (layout::frame_name(frame) + ".edits"); }

uint64_t grid_hash(const OccupancyGrid& grid) { return fnv1a(grid.labels().data(), grid.labels().size()); }

void save_edited_scan(const fs::path& dir, uint32_t frame, const GridSpec& spec, const OccupancyGrid& grid,
                      const std::vector<uint8_t>& provenance, OccupancyFormat format) {
  const fs::path file = edited_path(dir, frame), original = automatic_path(dir, frame);
  if (fs::exists(file) && !fs::exists(original)) write_file_atomically(original, read_file(file));
  std::vector<uint32_t> voxels;
  std::vector<uint8_t> kinds;
  for (size_t v = 0; v < provenance.size(); ++v)
    if (provenance[v] != kFromVote) {
      voxels.push_back(static_cast<uint32_t>(v));
      kinds.push_back(provenance[v]);
    }
  // Provenance first: a grid on disk never claims fewer edits than it holds.
  write_npz(provenance_path(dir, frame), {{"voxels", make_npy("<u4", {voxels.size()}, voxels)},
                                          {"provenance", make_npy("|u1", {kinds.size()}, kinds)}});
  write_occupancy(file, grid, format, spec, Ontology::default_ontology());
  std::error_code ignored;
  fs::remove(journal_path(dir, frame), ignored);
}

std::vector<uint8_t> read_provenance(const fs::path& dir, uint32_t frame, size_t voxel_count) {
  std::vector<uint8_t> out(voxel_count, kFromVote);
  const fs::path file = provenance_path(dir, frame);
  if (!fs::exists(file)) return out;
  const auto arrays = read_npz(file);
  const auto voxels = arrays.find("voxels"), kinds = arrays.find("provenance");
  if (voxels == arrays.end() || kinds == arrays.end() || voxels->second.dtype != "<u4" || kinds->second.dtype != "|u1" ||
      voxels->second.element_count() != kinds->second.element_count())
    throw DataError(file, "expected arrays voxels (<u4) and provenance (|u1) of one length");
  const auto* v = voxels->second.as<uint32_t>();
  const auto* k = kinds->second.as<uint8_t>();
  for (size_t n = 0; n < voxels->second.element_count(); ++n) {
    if (v[n] >= voxel_count) throw DataError(file, "voxel " + std::to_string(v[n]) + " is outside the grid");
    out[v[n]] = k[n];
  }
  return out;
}

void write_journal(const fs::path& file, const OccupancyGrid& saved, const OccupancyGrid& current,
                   const std::vector<uint8_t>& saved_provenance, const std::vector<uint8_t>& provenance) {
  std::string payload;
  uint32_t count = 0;
  for (size_t v = 0; v < current.size(); ++v)
    if (current.labels()[v] != saved.labels()[v] || provenance[v] != saved_provenance[v]) {
      put(payload, static_cast<uint32_t>(v));
      put(payload, current.labels()[v]);
      put(payload, provenance[v]);
      ++count;
    }
  std::string bytes(kJournalMagic, sizeof kJournalMagic);
  put(bytes, grid_hash(saved));
  put(bytes, count);
  bytes += payload;
  put(bytes, fnv1a(bytes.data(), bytes.size()));
  fs::create_directories(file.parent_path());
  write_file_atomically(file, bytes);
}

Journal read_journal(const fs::path& file, size_t voxel_count) {
  const std::string bytes = read_file(file);
  if (bytes.size() < sizeof kJournalMagic + 20 || std::memcmp(bytes.data(), kJournalMagic, sizeof kJournalMagic) != 0)
    throw DataError(file, "not a WildOcc edit journal");
  size_t at = sizeof kJournalMagic;
  Journal journal;
  journal.base_hash = take<uint64_t>(bytes, at, file);
  const auto count = take<uint32_t>(bytes, at, file);
  if (bytes.size() != at + static_cast<size_t>(count) * 6 + 8) throw DataError(file, "journal is truncated");
  for (uint32_t n = 0; n < count; ++n) {
    Journal::Entry e{take<uint32_t>(bytes, at, file), take<uint8_t>(bytes, at, file), take<uint8_t>(bytes, at, file)};
    if (e.voxel >= voxel_count) throw DataError(file, "journal names voxel " + std::to_string(e.voxel) + " outside the grid");
    journal.entries.push_back(e);
  }
  if (take<uint64_t>(bytes, at, file) != fnv1a(bytes.data(), at - 8)) throw DataError(file, "journal checksum does not match");
  return journal;
}

std::vector<uint32_t> journaled_frames(const fs::path& dir) {
  std::vector<uint32_t> frames;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir / ".journal", ec)) {
    const fs::path p = entry.path();
    if (p.extension() != ".edits") continue;
    try {
      frames.push_back(static_cast<uint32_t>(std::stoul(p.stem().string())));
    } catch (const std::exception&) {
    }
  }
  std::sort(frames.begin(), frames.end());
  return frames;
}

}  // namespace wildocc
