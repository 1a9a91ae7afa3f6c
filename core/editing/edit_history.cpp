#include "core/editing/edit_history.h"

#include <cstring>
#include <string_view>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/fnv1a.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr std::string_view kMagic = "WILDOCC-HISTORY-2\n";
constexpr std::string_view kMagicVersion1 = "WILDOCC-HISTORY-1\n";
constexpr size_t kChecksumBytes = sizeof(uint64_t);
constexpr uint32_t kMaxCount = 1u << 28;  // no field of a real history comes near; larger means corrupt

void put(std::string& out, const void* p, size_t n) {
  out.append(static_cast<const char*>(p), n);
}
template <typename T>
void put(std::string& out, T value) {
  put(out, &value, sizeof value);
}

class Reader {
 public:
  Reader(std::string_view bytes, const fs::path& file) : bytes_(bytes), file_(file) {}
  template <typename T>
  T get() {
    T value;
    need(sizeof value);
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return value;
  }
  // A count of items of at least `each` bytes: more than the bytes left means corrupt.
  uint32_t count(size_t each = 1) {
    const auto n = get<uint32_t>();
    if (n > kMaxCount || n * each > bytes_.size() - at_)
      throw DataError(file_, "corrupt edit history (a count of " + std::to_string(n) + ")");
    return n;
  }
  std::string text(size_t n) {
    need(n);
    std::string s(bytes_.substr(at_, n));
    at_ += n;
    return s;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  void need(size_t n) const {
    if (bytes_.size() - at_ < n) throw DataError(file_, "truncated edit history");
  }
  std::string_view bytes_;
  const fs::path& file_;
  size_t at_ = 0;
};

// The body between the magic and the checksum, once the checksum matches.
std::string_view checked_body(const std::string& bytes, const fs::path& file) {
  if (bytes.starts_with(kMagicVersion1))
    throw DataError(file, "an edit history of version 1 (no checksum) is not read: its undo steps are dropped, "
                          "the saved labels are not affected");
  if (!bytes.starts_with(kMagic)) throw DataError(file, "not a WildOcc edit history");
  if (bytes.size() < kMagic.size() + kChecksumBytes) throw DataError(file, "truncated edit history");
  const size_t end = bytes.size() - kChecksumBytes;
  uint64_t recorded;
  std::memcpy(&recorded, bytes.data() + end, sizeof recorded);
  if (recorded != fnv1a(bytes.data(), end)) throw DataError(file, "edit history checksum does not match (a damaged file)");
  return std::string_view(bytes).substr(kMagic.size(), end - kMagic.size());
}

// The history's steps, read from the body (every count bounded by what is left).
EditHistory parse_history(std::string_view body, const fs::path& file) {
  Reader in(body, file);
  EditHistory history;
  for (uint32_t n = in.count(12); n > 0; --n) {
    const auto frame = in.get<uint32_t>();
    history.saved_hash[frame] = in.get<uint64_t>();
  }
  history.steps.resize(in.count(8));
  for (EditStep& step : history.steps) {
    step.text = in.text(in.count());
    step.parts.resize(in.count(8));
    for (auto& part : step.parts) {
      part.frame = in.get<uint32_t>();
      const uint32_t changes = in.count(8);
      part.edit.changes.resize(changes);
      part.provenance_before.resize(changes);
      part.provenance_after.resize(changes);
      for (uint32_t c = 0; c < changes; ++c) {
        part.edit.changes[c].index = in.get<uint32_t>();
        part.edit.changes[c].before = in.get<uint8_t>();
        part.edit.changes[c].after = in.get<uint8_t>();
        part.provenance_before[c] = in.get<uint8_t>();
        part.provenance_after[c] = in.get<uint8_t>();
      }
      if (!history.saved_hash.count(part.frame))
        throw DataError(file, "corrupt edit history (a step on an unrecorded scan)");
    }
  }
  if (!in.done()) throw DataError(file, "corrupt edit history (bytes after the last step)");
  return history;
}
}  // namespace

fs::path edit_history_path(const fs::path& labels_dir) {
  return labels_dir / ".wildocc" / "history.bin";
}

void write_edit_history(const fs::path& file, const EditHistory& history) {
  std::string out(kMagic);
  put<uint32_t>(out, static_cast<uint32_t>(history.saved_hash.size()));
  for (const auto& [frame, hash] : history.saved_hash) {
    put(out, frame);
    put(out, hash);
  }
  put<uint32_t>(out, static_cast<uint32_t>(history.steps.size()));
  for (const EditStep& step : history.steps) {
    put<uint32_t>(out, static_cast<uint32_t>(step.text.size()));
    put(out, step.text.data(), step.text.size());
    put<uint32_t>(out, static_cast<uint32_t>(step.parts.size()));
    for (const auto& part : step.parts) {
      put(out, part.frame);
      put<uint32_t>(out, static_cast<uint32_t>(part.edit.size()));
      for (size_t c = 0; c < part.edit.size(); ++c) {
        const VoxelChange& change = part.edit.changes[c];
        put(out, change.index);
        put(out, change.before);
        put(out, change.after);
        put(out, part.provenance_before[c]);
        put(out, part.provenance_after[c]);
      }
    }
  }
  put<uint64_t>(out, fnv1a(out.data(), out.size()));
  fs::create_directories(file.parent_path());
  write_file_atomically(file, out);
}

EditHistory read_edit_history(const fs::path& file) {
  const std::string bytes = read_file(file);
  return parse_history(checked_body(bytes, file), file);
}

EditHistory read_edit_history(const fs::path& file, size_t voxel_count) {
  EditHistory history = read_edit_history(file);
  // A checksum vouches for the bytes, not for the grid they are applied to.
  for (const EditStep& step : history.steps)
    for (const auto& part : step.parts)
      for (const VoxelChange& change : part.edit.changes)
        if (change.index >= voxel_count)
          throw DataError(file, "corrupt edit history (voxel " + std::to_string(change.index) + " of scan " +
                                    std::to_string(part.frame) + " is outside a grid of " + std::to_string(voxel_count) +
                                    " voxels)");
  return history;
}

}  // namespace wildocc
