// read_point_cloud (core/formats/cloud_io.h) on a .ply (core/formats/ply_reader), as the
// studio opens --save-intermediate's aggregated cloud and `convert` its input.
#include "core/formats/cloud_io.h"
#include "core/formats/occupancy_io.h"
#include "core/ontology/ontology.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  const auto file = fuzz::write_input("cloud.ply", data, size);
  fuzz::refusal_is_fine([&] {
    const PointCloud cloud = read_point_cloud(file);
    // "Optional attributes are empty or one per point."
    const size_t n = cloud.size();
    for (size_t m : {cloud.intensity.size(), cloud.labels.size(), cloud.colors.size(), cloud.source_scan.size()})
      if (m != 0 && m != n) __builtin_trap();
    // A voxel-centre cloud converts back to a grid (`convert x.ply y.npy`).
    (void)voxel_cloud_to_grid(cloud, fuzz::small_grid(), Ontology::default_ontology(), file);
  });
  return 0;
}
