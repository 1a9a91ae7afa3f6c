#include "core/formats/labels_folder.h"

#include <yaml-cpp/yaml.h>

#include "core/common/atomic_file.h"
#include "core/common/error.h"

namespace wildocc {
namespace fs = std::filesystem;

LabelsFolder read_labels_folder(const fs::path& dir) {
  LabelsFolder folder;
  const fs::path file = dir / kLabelsFolderFile;
  if (!fs::exists(file)) return folder;
  folder.grid = GridSpec::from_yaml_file(file);
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    if (const YAML::Node format = root["format"]) folder.format = parse_format(format.as<std::string>());
  } catch (const YAML::Exception& e) {
    throw DataError(file, std::string("invalid YAML: ") + e.what());
  } catch (const DataError&) {
    throw;
  } catch (const Error& e) {
    throw DataError(file, e.what());
  }
  return folder;
}

namespace {
std::string labels_folder_text(OccupancyFormat format, const GridSpec& grid) {
  const GridSpec recorded = format == OccupancyFormat::WildOccV1 ? GridSpec::preset("wildocc-v1") : grid;
  return "format: " + format_name(format) + "\n" + recorded.to_yaml();
}
}  // namespace

void record_labels_folder(const fs::path& dir, OccupancyFormat format, const GridSpec& grid) {
  write_file_atomically(dir / kLabelsFolderFile, labels_folder_text(format, grid));
}

bool record_labels_folder_unless_same(const fs::path& dir, OccupancyFormat format, const GridSpec& grid) {
  const std::string text = labels_folder_text(format, grid);
  const fs::path file = dir / kLabelsFolderFile;
  std::error_code ec;
  if (fs::is_regular_file(file, ec) && read_file(file) == text) return false;
  write_file_atomically(file, text);
  return true;
}

std::optional<OccupancyFormat> folder_format(const fs::path& dir, const std::optional<OccupancyFormat>& given) {
  if (given) return given;
  return read_labels_folder(dir).format;
}

}  // namespace wildocc
