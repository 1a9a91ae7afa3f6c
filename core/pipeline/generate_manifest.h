#pragma once
// The manifests `wildocc generate` writes (internal to core/pipeline): one
// window's entry, and a sequence folder's manifest.json, written by a whole run
// after each window and by `generate --merge` from the parts of a sharded run.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "core/pipeline/generate.h"

namespace wildocc {

inline constexpr const char* kGenerateVersion = "0.1.0";

nlohmann::json window_entry(const WindowReport& window, const std::string& config_hash);

struct SequenceTotals {
  size_t scans_written = 0, scans_skipped = 0, scans_kept_edited = 0;
  double seconds = 0;
};

// `windows`: entries by first scan, each with the config hash that wrote it.
void write_sequence_manifest(const std::filesystem::path& out, const nlohmann::json& config, const std::string& config_hash,
                             const std::filesystem::path& sequence_root, const SequenceTotals& totals,
                             const std::map<size_t, nlohmann::json>& windows);

}  // namespace wildocc
