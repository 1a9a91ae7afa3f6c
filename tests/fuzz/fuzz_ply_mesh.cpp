// read_mesh (core/formats/cloud_io.h) on a .ply triangle mesh, as the studio
// opens the pipeline's coarse / fine / whole-scene meshes.
#include "core/formats/cloud_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace wildocc;
  const auto file = fuzz::write_input("mesh.ply", data, size);
  fuzz::refusal_is_fine([&] {
    const TriangleMesh mesh = read_mesh(file);
    const size_t n = mesh.vertices.size();
    for (size_t m : {mesh.vertex_colors.size(), mesh.vertex_labels.size()})
      if (m != 0 && m != n) __builtin_trap();
    // Faces index vertices: the views draw them without checking again.
    for (const auto& face : mesh.faces)
      for (uint32_t v : face)
        if (v >= n) __builtin_trap();
  });
  return 0;
}
