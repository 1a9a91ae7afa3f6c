#pragma once
// The Classes dock: each class's colour, name, voxel count, show/hide and
// lock, and the z-slice under them. What it hides and locks is what the view
// and every edit tool obey (core/grid/voxel_geometry.h VoxelFilter,
// core/editing/voxel_edit.h EditRules).
#include <QWidget>
#include <array>
#include <optional>

#include "core/editing/voxel_edit.h"
#include "core/grid/grid_spec.h"
#include "core/grid/voxel_geometry.h"

class QLabel;
class QSlider;
class QTreeWidget;

namespace wildocc {

class ClassPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ClassPanel(QWidget* parent = nullptr);
  QTreeWidget* legend() const { return legend_; }

  // The grid whose layers the z-slice walks; shows all layers again.
  void set_grid(const GridSpec& spec);
  // Hides voxels above layer k; k < 0 shows all.
  void set_z_slice(int k);
  int z_slice() const { return z_slice_; }
  // Voxel count of each class; nullopt shows "–" (a difference holds kinds, not classes).
  void set_counts(const std::optional<std::array<size_t, 256>>& counts);
  // The shown classes and the z-slice (no clip box: the clipping panel adds it).
  VoxelFilter filter() const;
  EditRules lock_rules() const;

 signals:
  void filter_changed();

 private:
  QTreeWidget* legend_ = nullptr;
  QLabel* slice_label_ = nullptr;
  QSlider* z_slider_ = nullptr;
  GridSpec spec_;
  int z_slice_ = -1;
};

}  // namespace wildocc
