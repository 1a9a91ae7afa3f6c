#include "core/offocc/checkpoint_set.h"

#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "core/common/fnv1a.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr const char* kMeta = "checkpoint.json";
constexpr const char* kDigests = "digests";

std::string digest_of(const fs::path& file) {
  const std::string bytes = read_file(file);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(bytes.data(), bytes.size())));
  return hex;
}

std::string recorded_digest(const fs::path& dir, const nlohmann::json& meta, const std::string& name) {
  try {
    return meta.at(kDigests).at(name).get<std::string>();
  } catch (const std::exception&) {
    throw DataError(dir / kMeta, "records no digest of " + name);
  }
}

void rename_over(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (ec) throw DataError(to, "cannot replace file: " + ec.message());
}
}  // namespace

fs::path pending_checkpoint_file(const fs::path& dir, const std::string& name) { return dir / (name + ".next"); }

void commit_checkpoint(const fs::path& dir, const std::vector<std::string>& names, nlohmann::json meta) {
  for (const std::string& name : names) meta[kDigests][name] = digest_of(pending_checkpoint_file(dir, name));
  try {
    write_file_atomically(dir / kMeta, meta.dump(2));
  } catch (...) {
    discard_pending_checkpoint(dir, names);  // not committed: the previous set stands
    throw;
  }
  for (const std::string& name : names) rename_over(pending_checkpoint_file(dir, name), dir / name);
}

void discard_pending_checkpoint(const fs::path& dir, const std::vector<std::string>& names) noexcept {
  std::error_code ec;
  for (const std::string& name : names) fs::remove(pending_checkpoint_file(dir, name), ec);
}

fs::path committed_checkpoint_file(const fs::path& dir, const std::string& name, const nlohmann::json& meta) {
  if (!meta.contains(kDigests)) return dir / name;
  const std::string want = recorded_digest(dir, meta, name);
  for (const fs::path& file : {dir / name, pending_checkpoint_file(dir, name)})
    if (fs::exists(file) && digest_of(file) == want) return file;
  throw DataError(dir / name, "is not the file " + std::string(kMeta) + " records (digest " + want +
                                  "): the checkpoint folder was changed after it was saved");
}

void settle_checkpoint(const fs::path& dir, const std::vector<std::string>& names, const nlohmann::json& meta) {
  for (const std::string& name : names) {
    const fs::path pending = pending_checkpoint_file(dir, name);
    if (!fs::exists(pending)) continue;
    if (meta.contains(kDigests) && committed_checkpoint_file(dir, name, meta) == pending)
      rename_over(pending, dir / name);  // the commit was cut short before this rename
    else
      fs::remove(pending);  // a save that never committed
  }
}

}  // namespace wildocc
