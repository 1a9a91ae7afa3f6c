#pragma once
// A folder a command fills with grids or a checkpoint (`wildocc infer`,
// `baseline`, `train --out`): held with the folder lock (folder_lock.h) for
// as long as the command writes, and refused when it holds scans edited by
// hand in the studio (NNNNNN_provenance.npz) unless the user forces it. A
// mistyped --out used to replace a day of edits with no word (issue 34,
// fault 5); `generate` keeps such scans as they are instead (generate.h).
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/folder_lock.h"

namespace wildocc {

// The hand-edited scans' provenance files in DIR, sorted; none when DIR does not exist.
std::vector<std::filesystem::path> hand_edited_scans(const std::filesystem::path& dir);

// Takes DIR's lock (exclusive; FolderBusy names the holder), then throws
// DataError naming DIR when it holds hand-edited scans and `force` is false.
// `program` names the holder for a second writer ("wildocc infer").
FolderLock claim_output_folder(const std::filesystem::path& dir, const std::string& program, bool force);

}  // namespace wildocc
