#pragma once
// Which config wrote a generated scan. The pipeline writes NNNNNN.npy, then
// (masks on) NNNNNN_masks.npz, then NNNNNN_vote.npz holding, besides the
// vote's columns, the config hash, a digest of the .npy's bytes and, when it
// wrote masks, a digest of the masks file's bytes. A scan counts as done for
// a config only when its side file names that config and each digest matches
// the file beside it, so neither a run with another config nor a crash
// between the writes nor a lost masks file can pass for a finished scan on
// resume or at --merge.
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
inline constexpr const char* kMasksDigestMember = "masks_digest";

// NNNNNN_masks.npz beside NNNNNN.npy.
std::filesystem::path masks_file_of(const std::filesystem::path& grid_file);

}  // namespace wildocc
