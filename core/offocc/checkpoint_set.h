#pragma once
// A checkpoint is three files that belong together: model.pt, optimizer.pt and
// checkpoint.json (issue 12). Each is written atomically, but a run killed
// between two of them used to leave an epoch-N model under an epoch-(N-1)
// checkpoint.json. So the weights are written as NAME.next first, then
// checkpoint.json (the commit) records their digests, then NAME.next is
// renamed to NAME. Whatever moment a run stops, checkpoint.json names the
// digest of a file that is there: NAME, or NAME.next when it stopped between
// the commit and the renames. No torch here.
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

namespace wildocc {

// NAME.next: where a save writes NAME before its commit.
std::filesystem::path pending_checkpoint_file(const std::filesystem::path& dir, const std::string& name);

// After every NAME.next of `names` is written: records their digests in
// `meta`, writes checkpoint.json, then renames each NAME.next to NAME. A
// failed checkpoint.json write removes the NAME.next files and rethrows.
void commit_checkpoint(const std::filesystem::path& dir, const std::vector<std::string>& names, nlohmann::json meta);

// Removes the NAME.next files of a save that failed before its commit.
void discard_pending_checkpoint(const std::filesystem::path& dir, const std::vector<std::string>& names) noexcept;

// The file holding NAME's committed content (NAME, or NAME.next after a stop
// between the commit and the renames). A checkpoint.json without digests
// (saved before they existed) vouches for NAME. Throws DataError when neither
// file matches the recorded digest.
std::filesystem::path committed_checkpoint_file(const std::filesystem::path& dir, const std::string& name,
                                                const nlohmann::json& meta);

// Before a resumed run writes again: finishes the renames of a commit cut
// short, and removes NAME.next files that no commit vouches for.
void settle_checkpoint(const std::filesystem::path& dir, const std::vector<std::string>& names, const nlohmann::json& meta);

}  // namespace wildocc
