// The Open3D plugin: screened Poisson reconstruction (Open3D's PoissonRecon),
// built as its own shared library so that only a program that reconstructs
// maps Open3D and the VTK libraries it links (poisson_process.cpp loads it at
// the first solve; 107 libraries at `wildocc` start-up without it, 144 with).
#include <open3d/geometry/PointCloud.h>
#include <open3d/geometry/TriangleMesh.h>
#include <open3d/utility/Logging.h>

#include "core/pipeline/poisson_process.h"

extern "C" __attribute__((visibility("default"))) void wildocc_open3d_poisson_solve(const wildocc::OrientedPoints& in, int depth,
                                                                                   double scale, wildocc::PoissonMesh& out,
                                                                                   std::vector<double>& densities) {
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  open3d::geometry::PointCloud cloud;
  cloud.points_ = in.points;
  cloud.normals_ = in.normals;
  auto [mesh, density] = open3d::geometry::TriangleMesh::CreateFromPointCloudPoisson(
      cloud, static_cast<size_t>(depth), 0, static_cast<float>(scale), /*linear_fit=*/false, /*n_threads=*/1);
  out.vertices = std::move(mesh->vertices_);
  out.triangles = std::move(mesh->triangles_);
  densities = std::move(density);
}
static_assert(std::is_same_v<decltype(&wildocc_open3d_poisson_solve), wildocc::PoissonEntry>);
