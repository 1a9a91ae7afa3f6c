#include "core/pipeline/scan_record.h"

#include "core/common/atomic_file.h"
#include "core/common/fnv1a.h"
#include "core/formats/npz.h"

namespace wildocc {
namespace fs = std::filesystem;

fs::path masks_file_of(const fs::path& grid_file) {
  return grid_file.parent_path() / (grid_file.stem().string() + "_masks.npz");
}

ScanRecord read_scan_record(const fs::path& grid_file, const fs::path& side_file, const std::string& config_hash) {
  ScanRecord record;
  std::error_code ec;
  if (!fs::exists(grid_file, ec) || !fs::exists(side_file, ec)) return record;
  try {
    const auto side = read_npz(side_file);
    const auto hash = side.find(kConfigHashMember);
    const auto digest = side.find(kGridDigestMember);
    if (hash != side.end() && hash->second.dtype == "|u1")
      record.config_hash.assign(hash->second.data.begin(), hash->second.data.end());
    const bool digest_usable = digest != side.end() && digest->second.dtype == "<u8" && digest->second.data.size() == 8;
    if (!digest_usable) {
      record.state = ScanState::OtherConfig;  // written before scans recorded their config
      return record;
    }
    const std::string grid = read_file(grid_file);
    if (fnv1a(grid.data(), grid.size()) != *digest->second.as<uint64_t>()) return record;  // interrupted pair
    // Masks recorded: the file must be there and be the one recorded.
    if (const auto masks = side.find(kMasksDigestMember); masks != side.end()) {
      if (masks->second.dtype != "<u8" || masks->second.data.size() != 8) return record;
      const fs::path masks_file = masks_file_of(grid_file);
      if (!fs::exists(masks_file, ec)) return record;
      const std::string bytes = read_file(masks_file);
      if (fnv1a(bytes.data(), bytes.size()) != *masks->second.as<uint64_t>()) return record;
    }
    record.state = record.config_hash == config_hash ? ScanState::Done : ScanState::OtherConfig;
  } catch (const std::exception&) {
    record.state = ScanState::Missing;
  }
  return record;
}

}  // namespace wildocc
