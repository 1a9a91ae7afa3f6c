#include "core/formats/output_folder.h"

#include <algorithm>

#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr std::string_view kProvenanceSuffix = "_provenance.npz";  // core/editing/edited_labels.h

// "000003_provenance.npz" or "000003_provenance.npz and 4 more".
std::string list_some(const std::vector<fs::path>& files) {
  std::string text = files.front().filename().string();
  if (files.size() > 1) text += " and " + std::to_string(files.size() - 1) + " more";
  return text;
}
}  // namespace

std::vector<fs::path> hand_edited_scans(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file() && entry.path().filename().string().ends_with(kProvenanceSuffix))
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

FolderLock claim_output_folder(const fs::path& dir, const std::string& program, bool force) {
  // The lock first: the studio that holds the folder is named, not its edits counted.
  FolderLock lock = FolderLock::acquire(dir, program);
  const std::vector<fs::path> edited = hand_edited_scans(dir);
  if (!edited.empty() && !force)
    throw DataError(dir, "holds " + std::to_string(edited.size()) + " scan" + (edited.size() > 1 ? "s" : "") +
                             " edited by hand in the studio (" + list_some(edited) + "); " + program +
                             " would write over them: use another --out, or --force to overwrite");
  return lock;
}

}  // namespace wildocc
