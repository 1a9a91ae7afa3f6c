#pragma once
// The studio's main window: sequence panel (scan list, timeline, play), the
// 3D view (points and voxel layers), the camera image with projected points,
// the class legend (colour, name, voxel count, show/hide) and the properties
// of the picked voxel.
#include <QMainWindow>
#include <array>
#include <filesystem>
#include <memory>
#include <map>
#include <optional>
#include <set>

#include "core/grid/grid_spec.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/voxel_geometry.h"
#include "core/editing/review_queue.h"
#include "core/editing/voxel_edit.h"
#include "core/formats/occupancy_io.h"
#include "core/rellis/sequence.h"
#include "widgets/views/scene_layers.h"

class QListWidget;
class QSlider;
class QTimer;
class QLabel;
class QAction;
class QTreeWidget;
class QTableWidget;
class QMenu;
class QCheckBox;
class QSpinBox;

namespace wildocc {

struct DatasetSelection;
class SceneView;
class ImageView;
class BackgroundJob;
class ConfusionMatrix;
class LabelEditor;
class EditTools;

// Difference: generated labels against the truth (core/metrics/grid_diff.h).
// Edits: the edited labels against the pipeline's automatic grid.
// Prediction: OFFOcc's grid of the scan; PredictionDiff: it against the ground
// truth (the labels folder, else the synthetic truth): true positive, false
// negative, false positive, wrong class.
enum class VoxelSource { None, Labels, Truth, Difference, Edits, Prediction, PredictionDiff };

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Open a sequence / a folder of WildOcc .npy grids for it. On bad input
  // they show the error (when interactive) and return it; empty on success.
  // `folder` may be a dataset root (a folder of sequences, as the release
  // unpacks) or ROOT@split / SEQ@split: the sequence chooser lists them and
  // the first (or `sequence_name`) opens.
  std::optional<QString> open_sequence(const QString& folder, bool interactive = true,
                                       const QString& sequence_name = {});
  // The sequences of the opened dataset root (empty for one sequence), and a
  // switch to one of them (through the unsaved-edits prompt). A labels folder
  // of a dataset (OUT of `generate ROOT`) follows: OUT/<seq>/.
  QStringList dataset_sequences() const;
  std::optional<QString> switch_sequence(int index, bool interactive = true);
  // Read labels folders in this format whatever their grid.yaml says (--labels-format).
  void set_labels_format(std::optional<OccupancyFormat> format) { forced_labels_format_ = format; }
  // Where else calibration is looked for (--calib-root).
  void set_calibration_roots(std::vector<std::filesystem::path> roots) { open_options_.calib_roots = std::move(roots); }
  std::optional<QString> open_labels(const QString& folder, bool interactive = true);
  // The compare view shows this folder's grids instead of the truth (e.g. a
  // --mode single run beside the c2f one).
  std::optional<QString> open_compare_labels(const QString& folder, bool interactive = true);
  // Hides voxels above layer k (z-slice); k < 0 shows all.
  void set_z_slice(int k);
  void show_scan(int index);
  void set_voxel_source(VoxelSource source);
  void pick_voxel(const VoxelIndex& voxel);
  // A second 3D view beside the first, showing the truth, with a shared camera.
  void set_compare(bool on);
  // 0 aggregated cloud, 1 ground mesh, 2 non-ground mesh, 3 whole-scene mesh.
  void set_window_layer(int layer, bool on);
  SceneView* compare_view() const { return compare_view_; }
  // Voxels outside [lo, hi] (indices, inclusive) are hidden; nullopt clears.
  void set_coloring(CloudColoring coloring);
  void set_clip_box(std::optional<std::pair<VoxelIndex, VoxelIndex>> box);
  // Runs the ground-truth pipeline for the current scan's window on a worker
  // thread (progress dialog, Cancel) into `out` (default: the studio's cache
  // for this sequence, reused while the config is unchanged), then shows it.
  void generate_current_window(const QString& out = {});
  BackgroundJob& job() { return *job_; }
  QString cache_folder() const;
  LabelEditor& editor() { return *editor_; }
  EditTools& edit_tools() { return *edit_tools_; }
  // Saves the edited labels (Ctrl+S); false with the error shown / returned.
  bool save_labels(QString* error = nullptr);
  // "Apply to window": carries the current scan's last edit to the other
  // scans of its window; `confirm` asks first with the preview (voxels, scans).
  // Returns the number of voxels changed.
  size_t apply_last_edit_to_window(bool confirm);
  // The clipping box's voxels take the Edit panel's class, or are cleared.
  bool edit_box(bool clear);
  // The review queue of the current scan: voxels under the confidence threshold.
  void set_review_threshold(double threshold);
  size_t review_queue_size() const { return review_.size(); }
  size_t reviewed_count() const;
  // Moves to the next / previous queued voxel: flies there and shows its properties.
  void review_step(int delta);
  std::optional<VoxelIndex> review_current() const;
  // OFFOcc: the checkpoint (setting offocc/checkpoint), a run on the current
  // scan in the background, its overlay and the per-class IoU table.
  void set_offocc_checkpoint(const QString& folder);
  bool run_offocc();
  // A prediction made elsewhere (tests, or a folder of `wildocc infer` output).
  void set_prediction(size_t scan, OccupancyGrid prediction);
  bool has_prediction(size_t scan) const { return predictions_.count(scan) > 0; }
  // IoU (%) of a class for the current scan / over all scans run; NaN when undefined. Class 0: geometry.
  double prediction_iou(uint8_t cls, bool all_scans) const;
  // Shows only the voxels where truth or prediction is this class (a click in the table); 0 clears.
  void highlight_class(uint8_t cls);
  QTableWidget* iou_table() const { return iou_table_; }
  // Recent sequences (QSettings), newest first.
  QStringList recent_sequences() const;
  // Window geometry and dock layout from the last interactive run.
  void restore_settings();

  int current_scan() const { return current_; }
  VoxelSource voxel_source() const { return source_; }
  const Sequence* sequence() const { return sequence_ ? &*sequence_ : nullptr; }
  const OccupancyGrid* shown_grid() const { return grid_loaded_ ? &grid_ : nullptr; }
  SceneView* scene_view() const { return scene_view_; }
  ImageView* image_view() const { return image_view_; }
  QListWidget* scan_list() const { return scan_list_; }
  QTreeWidget* legend() const { return legend_; }
  QString properties_text() const;

 private:
  void build_actions();
  void build_docks();
  void choose_sequence();
  void choose_labels();
  void step(int delta);
  void toggle_play();
  void update_title();
  void load_grid();
  void update_legend();
  void update_overlay(const Scan& scan);
  void apply_legend_filter();
  VoxelFilter legend_filter() const;
  void show_shortcuts();
  void closeEvent(QCloseEvent* event) override;
  // Save / Discard / Cancel when there are unsaved edits; true: go on.
  bool settle_unsaved_edits();
  void offer_recovery();
  void on_edited(size_t scan);
  EditRules lock_rules() const;
  void build_edit_docks();
  void build_edit_actions(QMenu* edit);
  void rebuild_review_queue();
  void update_review_label();
  void build_iou_dock();
  void update_iou_table();
  std::optional<OccupancyGrid> reference_grid();
  void build_clip_dock();
  void update_recent_menu();
  void update_world_layers_of(SceneView& view, const std::optional<std::filesystem::path>& labels,
                              std::optional<std::filesystem::path>& loaded);
  // The error for a labels folder that does not exist (shown when interactive).
  std::optional<QString> missing_labels_folder(const QString& folder, bool interactive);
  std::vector<std::vector<Eigen::Vector3f>> guides_for(size_t scan) const;
  std::optional<std::filesystem::path> grid_file(VoxelSource source) const;
  std::optional<OccupancyGrid> read_grid(VoxelSource source);

  std::optional<QString> open_single_sequence(const QString& folder, bool interactive);
  std::optional<QString> open_labels_folder(const QString& folder, bool interactive);
  void build_dataset_bar();

  std::optional<Sequence> sequence_;
  std::optional<std::filesystem::path> labels_dir_, compare_dir_;
  std::optional<OccupancyFormat> forced_labels_format_;
  OccupancyFormat labels_format_ = OccupancyFormat::WildOcc, compare_format_ = OccupancyFormat::WildOcc;
  SequenceOpenOptions open_options_;
  std::unique_ptr<DatasetSelection> dataset_;                 // a dataset root is open
  std::optional<std::filesystem::path> dataset_labels_;       // labels of the whole dataset (OUT/<seq>/)
  class QComboBox* sequence_chooser_ = nullptr;
  class QToolBar* dataset_bar_ = nullptr;
  int z_slice_ = -1;
  QSlider* z_slider_ = nullptr;
  GridSpec grid_spec_;
  OccupancyGrid grid_, compare_grid_;
  bool compare_ = false;
  SceneView* compare_view_ = nullptr;
  QAction* compare_action_ = nullptr;
  bool grid_loaded_ = false;
  std::vector<uint32_t> grid_rows_;  // occupied voxels in file order (C order)
  std::vector<float> confidence_, nearest_;
  VoxelSource source_ = VoxelSource::Truth;
  int current_ = -1;
  bool overlay_ = true;
  SceneView* scene_view_ = nullptr;
  ImageView* image_view_ = nullptr;
  QListWidget* scan_list_ = nullptr;
  QSlider* timeline_ = nullptr;
  QSlider* opacity_ = nullptr;
  QTreeWidget* legend_ = nullptr;
  QLabel* properties_ = nullptr;
  QTimer* play_timer_ = nullptr;
  QLabel* status_ = nullptr;
  QAction* play_action_ = nullptr;
  std::vector<QAction*> source_actions_, coloring_actions_;
  // The pipeline's window layers (--save-intermediate), loaded when shown.
  std::array<QAction*, 4> world_actions_{};
  std::optional<std::filesystem::path> world_folder_, compare_world_folder_;
  std::optional<std::pair<VoxelIndex, VoxelIndex>> clip_box_;
  QCheckBox* clip_check_ = nullptr;
  std::array<QSpinBox*, 6> clip_spins_{};
  QMenu* recent_menu_ = nullptr;
  BackgroundJob* job_ = nullptr;
  LabelEditor* editor_ = nullptr;
  EditTools* edit_tools_ = nullptr;
  std::vector<ReviewItem> review_;
  std::map<size_t, std::set<uint32_t>> reviewed_;  // per scan, voxels visited in the queue
  int review_position_ = -1;
  double review_threshold_ = 0.6;
  QListWidget* review_list_ = nullptr;
  QLabel* review_label_ = nullptr;
  std::map<size_t, OccupancyGrid> predictions_;
  std::map<size_t, std::unique_ptr<ConfusionMatrix>> confusions_;
  uint8_t highlight_ = 0;
  QTableWidget* iou_table_ = nullptr;
  void update_world_layers();
};

}  // namespace wildocc
