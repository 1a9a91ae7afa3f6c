#pragma once
// What the 3D view draws around the voxels of a scan: the trajectory, the
// camera frustum, the grid's and the clipping box's outlines (guides), and
// the ground-truth pipeline's layers of the scan's window (aggregated cloud,
// meshes; written by `wildocc generate --save-intermediate`).
#include <QString>
#include <array>
#include <filesystem>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "app/studio/panels/clip_panel.h"
#include "core/grid/grid_spec.h"

namespace wildocc {

class Sequence;
class SceneView;

// Polylines in the scan's ego frame; `marked`: a voxel boxed (the review queue's).
std::vector<std::vector<Eigen::Vector3f>> scan_guides(const Sequence& sequence, const GridSpec& spec,
                                                      size_t scan, const std::optional<VoxelBox>& clip,
                                                      const std::optional<VoxelIndex>& marked = std::nullopt);

// Shows the window layers chosen in `shown` (aggregate, ground, non-ground,
// whole-scene mesh) in `view`, reading them from the labels folder's
// intermediate outputs when `loaded` (the folder the view holds) differs.
// Returns what the user should know (nothing to show, a file that failed to read), or empty.
QString update_window_layers(SceneView& view, const Sequence& sequence, const GridSpec& spec, size_t scan,
                             const std::optional<std::filesystem::path>& labels,
                             std::optional<std::filesystem::path>& loaded, const std::array<bool, 4>& shown);

}  // namespace wildocc
