#include "core/formats/occupancy_convert.h"

#include <algorithm>
#include <set>

#include "core/common/error.h"
#include "core/common/progress.h"

namespace wildocc {
namespace fs = std::filesystem;

std::string format_extension(OccupancyFormat format) {
  switch (format) {
    case OccupancyFormat::WildOcc:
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
    } else if (p.extension() == format_extension(format)) {
      files.insert(p);
    }
  }
  return {files.begin(), files.end()};
}

}  // namespace

size_t convert_occupancy(const fs::path& in, const fs::path& out, const OccupancyConversion& c, const Ontology& ontology,
                         Progress& progress) {
  if (!fs::is_directory(in)) {
    const OccupancyFormat from = resolve(c.from, in, "input"), to = resolve(c.to, out, "output");
    write_occupancy(out, read_occupancy(in, from, c.grid, ontology, c.options), to, c.grid, ontology, c.options);
    return 1;
  }
  if (!c.from || !c.to) throw DataError(in, "converting a folder needs --from and --to");
  const auto files = inputs_in(in, *c.from);
  if (files.empty()) throw DataError(in, "no " + format_name(*c.from) + " files in the folder");
  fs::create_directories(out);
  progress.begin("convert", files.size());
  for (size_t n = 0; n < files.size(); ++n) {
    progress.check_cancelled();
    const fs::path target = out / (files[n].stem().string() + format_extension(*c.to));
    write_occupancy(target, read_occupancy(files[n], *c.from, c.grid, ontology, c.options), *c.to, c.grid, ontology,
                    c.options);
    progress.advance(n + 1);
  }
  progress.end();
  return files.size();
}

}  // namespace wildocc
