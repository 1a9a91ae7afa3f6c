// A grid YAML (core/grid/grid_spec.h) and a labels folder's grid.yaml with its
// format line (core/formats/labels_folder.h). An accepted grid must be one an
// OccupancyGrid can be made of, or be refused there with an Error.
#include "core/formats/labels_folder.h"
#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  namespace fs = std::filesystem;
  static const fs::path folder = fuzz::fresh_dir("labels-folder");
  const fs::path file = folder / kLabelsFolderFile;
  fuzz::write_bytes(file, fuzz::as_view(data, size));
  fuzz::refusal_is_fine([&] {
    const GridSpec spec = GridSpec::from_yaml_file(file);
    (void)spec.describe();
    (void)GridSpec::from_yaml_file(file).same_geometry(spec);
    (void)spec.voxel_of(Eigen::Vector3d(1.0, 2.0, 0.5));
    (void)spec.to_yaml();
  });
  fuzz::refusal_is_fine([&] { (void)GridSpec::from_name_or_file(file.string()); });
  fuzz::refusal_is_fine([&] {
    const LabelsFolder recorded = read_labels_folder(folder);
    if (recorded.format) (void)format_name(*recorded.format);
    (void)folder_format(folder, std::nullopt);
  });
  return 0;
}
