#include "core/formats/occupancy_convert.h"

#include <algorithm>
#include <set>

#include "core/common/error.h"
#include "core/common/folder_lock.h"
#include "core/common/progress.h"
#include "core/formats/labels_folder.h"

namespace wildocc {
namespace fs = std::filesystem;

std::string format_extension(OccupancyFormat format) {
  switch (format) {
    case OccupancyFormat::WildOcc:
    case OccupancyFormat::WildOccV1:
    case OccupancyFormat::NuScenes: return ".npy";
    case OccupancyFormat::Occ3D: return ".npz";
    case OccupancyFormat::SemanticKitti: return ".label";
    case OccupancyFormat::Ply: return ".ply";
    case OccupancyFormat::Pcd: return ".pcd";
  }
  return "";
}

namespace {

OccupancyFormat resolve(const std::optional<OccupancyFormat>& given, const fs::path& file, const char* role) {
  if (given) return *given;
  if (auto guessed = guess_format(file)) return *guessed;
  throw DataError(file, std::string("cannot tell the ") + role + " format from the extension; pass --" +
                            (std::string(role) == "input" ? "from" : "to"));
}

std::vector<fs::path> inputs_in(const fs::path& dir, OccupancyFormat format) {
  std::set<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const fs::path& p = entry.path();
    if (format == OccupancyFormat::SemanticKitti) {
      if (p.extension() == ".label" || p.extension() == ".bin") files.insert(fs::path(p).replace_extension());
    } else if (p.extension() == format_extension(format) && !p.stem().string().ends_with("_vote") && !p.stem().string().ends_with("_masks") &&
               !p.stem().string().ends_with("_provenance") && !p.stem().string().ends_with(".auto")) {
      files.insert(p);
    }
  }
  return {files.begin(), files.end()};
}

// The reader from the input's grid into the one written; `where` is named when they are not aligned.
FolderGridReader conversion_reader(const GridSpec& source, const OccupancyConversion& c, const fs::path& where) {
  const GridSpec target = c.to_grid.value_or(source);
  try {
    return FolderGridReader(source, target);
  } catch (const DataError&) {
    throw;
  } catch (const Error&) {
    throw DataError(where, "the input's grid " + source.describe() + " is not aligned with --to-grid " +
                               target.describe() + " (other voxel size or offset): converting would resample");
  }
}

size_t convert_folder(const fs::path& in, const fs::path& out, const OccupancyConversion& c, const Ontology& ontology,
                      Progress& progress) {
  if (!c.to) throw DataError(in, "converting a folder needs --to");
  const auto from = folder_format(in, c.from);
  const auto files = from ? inputs_in(in, *from) : std::vector<fs::path>{};
  if (files.empty()) {
    // A dataset's output (one folder per sequence, e.g. generate ROOT --out): convert each.
    size_t total = 0;
    std::vector<fs::path> subfolders;
    for (const auto& entry : fs::directory_iterator(in))
      if (entry.is_directory()) subfolders.push_back(entry.path());
    std::sort(subfolders.begin(), subfolders.end());
    for (const fs::path& sub : subfolders) {
      const auto sub_from = folder_format(sub, c.from);
      if (sub_from && !inputs_in(sub, *sub_from).empty())
        total += convert_folder(sub, out / sub.filename(), c, ontology, progress);
    }
    if (total == 0)
      throw DataError(in, from ? "no " + format_name(*from) + " files in the folder or its sub-folders"
                               : "no grid.yaml records the format here or in sub-folders: pass --from");
    return total;
  }
  // The files lie on the grid grid.yaml records (issue 35): a --grid naming another is refused.
  const auto recorded = recorded_grid(in, from);
  if (recorded && c.grid) check_requested_grid(in, from, *c.grid);
  const FolderGridReader reader = conversion_reader(recorded.value_or(c.grid.value_or(GridSpec::paper_default())), c,
                                                    recorded ? in / kLabelsFolderFile : in);
  fs::create_directories(out);
  const FolderLock lock = FolderLock::acquire(out, "wildocc convert");  // one writer per folder (issue 12)
  progress.begin("convert " + in.filename().string(), files.size());
  for (size_t n = 0; n < files.size(); ++n) {
    progress.check_cancelled();
    const fs::path target = out / (files[n].stem().string() + format_extension(*c.to));
    write_occupancy(target, reader.read(files[n], *from, ontology, c.options), *c.to, reader.target(), ontology,
                    c.options);
    progress.advance(n + 1);
  }
  progress.end();
  if (*c.to != OccupancyFormat::Ply && *c.to != OccupancyFormat::Pcd) record_labels_folder(out, *c.to, reader.target());
  return files.size();
}

}  // namespace

size_t convert_occupancy(const fs::path& in, const fs::path& out, const OccupancyConversion& c, const Ontology& ontology,
                         Progress& progress) {
  if (!fs::is_directory(in)) {
    const OccupancyFormat from = resolve(c.from, in, "input"), to = resolve(c.to, out, "output");
    const FolderGridReader reader = conversion_reader(c.grid.value_or(GridSpec::paper_default()), c, in);
    write_occupancy(out, reader.read(in, from, ontology, c.options), to, reader.target(), ontology, c.options);
    return 1;
  }
  return convert_folder(in, out, c, ontology, progress);
}

}  // namespace wildocc
