#pragma once
// Which config wrote a generated scan. The pipeline writes NNNNNN.npy, then
// NNNNNN_vote.npz holding, besides the vote's columns, the config hash and a
// digest of the .npy's bytes. A scan counts as done for a config only when
// its side file names that config and the digest matches the .npy beside it,
// so neither a run with another config nor a crash between the two writes
// can pass for a finished scan on resume.
#include <cstdint>
#include <filesystem>
#include <string>

namespace wildocc {

enum class ScanState {
  Missing,      // no grid, or a pair that does not belong together (interrupted write): redo
  Done,         // written by this config
  OtherConfig,  // a finished scan of another config (or of a version that recorded none)
};

struct ScanRecord {
  ScanState state = ScanState::Missing;
  std::string config_hash;  // the side file's, empty when it records none
};

// Never throws for a damaged pair: that reads as Missing.
ScanRecord read_scan_record(const std::filesystem::path& grid_file, const std::filesystem::path& side_file,
                            const std::string& config_hash);

// Member names in the side file.
inline constexpr const char* kConfigHashMember = "config_hash";
inline constexpr const char* kGridDigestMember = "grid_digest";

}  // namespace wildocc
