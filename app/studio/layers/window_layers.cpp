#include "app/studio/layers/window_layers.h"

#include <Eigen/Geometry>
#include <QCoreApplication>

#include "core/formats/cloud_io.h"
#include "core/pipeline/generate.h"
#include "core/rellis/projection.h"
#include "core/rellis/sequence.h"
#include "widgets/views/scene_layers.h"
#include "widgets/views/scene_view.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
void add_box(std::vector<std::vector<Eigen::Vector3f>>& lines, const Eigen::Vector3d& lo,
             const Eigen::Vector3d& hi) {
  const auto corner = [&](int c) {
    return Eigen::Vector3f((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
  };
  for (int c = 0; c < 8; ++c)
    for (int bit : {1, 2, 4})
      if (!(c & bit)) lines.push_back({corner(c), corner(c | bit)});
}
}  // namespace

std::vector<std::vector<Eigen::Vector3f>> scan_guides(const Sequence& sequence, const GridSpec& spec,
                                                      size_t scan, const std::optional<VoxelBox>& clip,
                                                      const std::optional<VoxelIndex>& marked) {
  // Everything in the scan's ego frame: the trajectory through every pose,
  // and the camera frustum out to 4 m.
  const Eigen::Isometry3d ego_from_world = (sequence.poses()[scan] * spec.sensor_to_ego.inverse()).inverse();
  std::vector<std::vector<Eigen::Vector3f>> lines(1);
  for (const auto& pose : sequence.poses())
    lines[0].push_back((ego_from_world * pose.translation()).cast<float>());
  if (sequence.calibration().camera_ready())  // no frustum drawn from a default mount
    for (const auto& edge : camera_frustum(sequence.calibration(), 4.0)) {
      lines.emplace_back();
      for (const auto& p : edge) lines.back().push_back((spec.sensor_to_ego * p).cast<float>());
    }
  add_box(lines, spec.min, spec.max());
  if (clip) {
    const auto& [lo, hi] = *clip;
    const double s = spec.voxel_size;
    add_box(lines, spec.min + s * Eigen::Vector3d(lo[0], lo[1], lo[2]),
            spec.min + s * Eigen::Vector3d(hi[0] + 1, hi[1] + 1, hi[2] + 1));
  }
  if (marked) {  // a box a little larger than the voxel, so that its faces do not hide it
    const Eigen::Vector3d c = spec.center((*marked)[0], (*marked)[1], (*marked)[2]);
    const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.6 * spec.voxel_size);
    add_box(lines, c - half, c + half);
  }
  return lines;
}

QString update_window_layers(SceneView& view, const Sequence& sequence, const GridSpec& spec, size_t scan,
                             const std::optional<fs::path>& labels, std::optional<fs::path>& loaded,
                             const std::array<bool, 4>& shown) {
  using W = SceneLayers::WorldLayer;
  const W kinds[4] = {W::Aggregate, W::GroundMesh, W::NonGroundMesh, W::SceneMesh};
  const char* files[4] = {"aggregated.ply", "ground_mesh.ply", "non_ground_mesh.ply", "scene_mesh.ply"};
  const bool any = shown[0] || shown[1] || shown[2] || shown[3];
  SceneLayers& layers = view.layers();
  QString problem;
  if (any && labels) {
    const auto folder = intermediate_folder(*labels, sequence, scan);
    if (folder != loaded) {
      layers.clear_world_layers();
      loaded = folder;
      if (!folder) {
        problem =
            QCoreApplication::translate("WindowLayers",
                                        "no intermediate outputs for this scan's window: Pipeline › Generate "
                                        "(Ctrl+G), or wildocc generate --save-intermediate");
      } else {
        try {
          if (fs::exists(*folder / files[0])) layers.set_world_cloud(read_point_cloud(*folder / files[0]));
          for (int l = 1; l < 4; ++l)
            if (fs::exists(*folder / files[l]))
              layers.set_world_mesh(kinds[l], read_mesh(*folder / files[l]));
        } catch (const std::exception& e) {
          problem = QString::fromStdString(e.what());
        }
      }
    }
  }
  const Eigen::Isometry3d world_from_ego = sequence.poses()[scan] * spec.sensor_to_ego.inverse();
  layers.set_ego_from_world(world_from_ego.inverse());
  for (size_t l = 0; l < 4; ++l) layers.set_world_visible(kinds[l], shown[l]);
  view.request_render();
  return problem;
}

}  // namespace wildocc
