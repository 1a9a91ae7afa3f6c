#pragma once
// The studio's main window: it puts the parts together and keeps them in
// step. Who owns what (docs/studio.md has the diagram):
//   StudioSession      what is open (sequence, labels folder, grid, scan) and the unsaved-edits rule
//   ActionRegistry     every action, its keys and menus (main_window_actions.cpp declares them)
//   voxel_layers()     what each voxel layer shows (layers/voxel_layers.h)
//   panels/            the docks: sequence, camera, classes, clipping box, review queue
//   jobs/              Pipeline › Generate and OFFOcc, on a worker thread
//   LabelEditor, EditTools   undoable edits and the tools of the 3D view
#include <QMainWindow>
#include <array>
#include <filesystem>
#include <optional>
#include <set>

#include "app/studio/label_editor.h"
#include "app/studio/layers/voxel_layers.h"
#include "app/studio/panels/clip_panel.h"
#include "core/editing/review_progress.h"
#include "core/formats/occupancy_io.h"
#include "core/formats/vote_side_file.h"
#include "core/grid/occupancy_grid.h"
#include "core/grid/voxel_geometry.h"
#include "core/rellis/sequence.h"
#include "widgets/views/scene_layers.h"

class QLabel;
class QListWidget;
class QTableWidget;
class QTimer;
class QTreeWidget;
class QComboBox;
class QToolBar;
class QPushButton;

namespace wildocc {

class ActionRegistry;
class BackgroundJob;
class CameraPanel;
class ClassPanel;
class EditTools;
class ImageView;
class LabelEditor;
class OffoccController;
class PipelineController;
class ReviewPanel;
class SceneView;
class SequencePanel;
class StudioSession;
class ScanCache;
struct ImagePoint;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Open a sequence / a folder of WildOcc .npy grids for it. On bad input
  // they show the error (when interactive) and return it; empty on success;
  // what was open stays open. With unsaved edits they ask first (interactive)
  // or refuse (not interactive): edits are never dropped.
  // `folder` may be a dataset root (a folder of sequences, as the release
  // unpacks) or ROOT@split / SEQ@split: the sequence chooser lists them and
  // the first (or `sequence_name`) opens.
  std::optional<QString> open_sequence(const QString& folder, bool interactive = true,
                                       const QString& sequence_name = {});
  // The sequences of the opened dataset root (empty for one sequence), and a
  // switch to one of them. A labels folder of a dataset (OUT of `generate ROOT`) follows: OUT/<seq>/.
  QStringList dataset_sequences() const;
  std::optional<QString> switch_sequence(int index, bool interactive = true);
  // Read labels folders in this format whatever their grid.yaml says (--labels-format).
  void set_labels_format(std::optional<OccupancyFormat> format);
  // Where else calibration is looked for (--calib-root).
  void set_calibration_roots(std::vector<std::filesystem::path> roots);
  std::optional<QString> open_labels(const QString& folder, bool interactive = true);
  // The compare view shows this folder's grids instead of the truth.
  std::optional<QString> open_compare_labels(const QString& folder, bool interactive = true);
  // Hides voxels above layer k (z-slice); k < 0 shows all.
  void set_z_slice(int k);
  void show_scan(int index);
  void set_voxel_source(VoxelSource source);
  void pick_voxel(const VoxelIndex& voxel);
  // A second 3D view beside the first, showing the truth, with a shared camera.
  void set_compare(bool on);
  // View › Hide unobserved voxels: every layer shows only voxels the scan's
  // visibility masks (mask_lidar or mask_camera) say were seen.
  void set_hide_unobserved(bool on);
  bool hides_unobserved() const { return hide_unobserved_; }
  // 0 aggregated cloud, 1 ground mesh, 2 non-ground mesh, 3 whole-scene mesh.
  void set_window_layer(int layer, bool on);
  SceneView* compare_view() const { return compare_view_; }
  void set_coloring(CloudColoring coloring);
  // Voxels outside [lo, hi] (indices, inclusive) are hidden; nullopt clears.
  void set_clip_box(std::optional<std::pair<VoxelIndex, VoxelIndex>> box);
  // Pipeline › Generate for the current scan's window into `out` (default:
  // the studio's cache for this sequence), then shows it. Settles unsaved edits first.
  void generate_current_window(const QString& out = {});
  BackgroundJob& job() { return *job_; }
  QString cache_folder() const;
  LabelEditor& editor() { return *editor_; }
  EditTools& edit_tools() { return *edit_tools_; }
  StudioSession& session() { return *session_; }
  ActionRegistry& actions() { return *actions_; }
  // Saves the edited labels (Ctrl+S); false with the error shown / returned.
  // On failure the files on disk stay the old ones and the edits stay here.
  bool save_labels(QString* error = nullptr);
  // The review campaign (main_window_review.cpp): the shown scan accepted
  // (its unsaved edits saved first) or rejected with a comment (asked in a
  // dialog when not given); the next scan nobody reviewed; a spot-check
  // sample the scan list and next_unreviewed keep to.
  bool accept_scan();
  bool reject_scan(std::optional<QString> comment = std::nullopt);
  bool next_unreviewed();
  bool set_review_sample(double percent, uint64_t seed);
  // The name in verdicts and in the scans' locks (before a labels folder opens).
  void set_review_user(const QString& user);
  // Active review time (issue 39, item 3): each key, click or wheel turn in
  // the focused window adds the time since the one before to the shown
  // scan, unless that pause was over a minute; written to review.json when
  // the scan changes, the labels folder changes or the window closes.
  // `now_ms`: milliseconds since the epoch (tests pass their own).
  void record_activity(qint64 now_ms);
  void flush_review_time();
  // Which scans the scan list shows (Scans › Show).
  enum class ReviewFilter { All, Unreviewed, Rejected };
  void set_review_filter(ReviewFilter filter);
  // Saves every scan of the folder, edited or not, into another folder and
  // goes on editing there (File › Save labels as…, offered when the journal fails).
  bool save_labels_as(const QString& folder, QString* error = nullptr);
  // "Apply to window": carries the current scan's last edit to the other
  // scans of its window; `confirm` asks first. Returns the number of voxels changed.
  size_t apply_last_edit_to_window(bool confirm);
  // Edit › Pre-label from prediction on the shown scan; returns the voxels filled.
  size_t prelabel_current_scan();
  // The clipping box's shown voxels take the Edit panel's class, or are cleared.
  bool edit_box(bool clear);
  // The clipping box's shown voxels take OFFOcc's prediction (provenance: accepted prediction).
  bool accept_prediction_in_box();
  // The review queue of the current scan: voxels under the confidence threshold.
  void set_review_threshold(double threshold);
  size_t review_queue_size() const;
  size_t reviewed_count() const;
  ReviewPanel& review() const { return *review_panel_; }
  ClipPanel& clip_panel() const { return *clip_panel_; }
  // Moves to the next / previous queued voxel: flies there and shows its properties.
  void review_step(int delta);
  std::optional<VoxelIndex> review_current() const;
  void set_offocc_checkpoint(const QString& folder);
  bool run_offocc();
  // A prediction made elsewhere (tests, or a folder of `wildocc infer` output).
  void set_prediction(size_t scan, OccupancyGrid prediction);
  // `wildocc infer --out DIR`: each shown scan's prediction read from DIR
  // (--predictions). Returns the problem with the current scan's, if any.
  std::optional<QString> set_predictions_folder(const QString& folder);
  // Pipeline › Generate's result (Ctrl+G): opened as labels, its crash journals offered back.
  void open_generated(const QString& folder);
  bool has_prediction(size_t scan) const;
  // IoU (%) of a class for the current scan / over all scans run; NaN when undefined. Class 0: geometry.
  double prediction_iou(uint8_t cls, bool all_scans) const;
  // Shows only the voxels where truth or prediction is this class (a click in the table); 0 clears.
  void highlight_class(uint8_t cls);
  QTableWidget* iou_table() const;
  QStringList recent_sequences() const;
  // Window geometry and dock layout from the last interactive run.
  void restore_settings();
  // Help › Shortcuts: every action with its keys.
  QString shortcuts_text() const;
  QString about_text() const;  // Help › About: version and git revision
  // The status bar's message (what a failed operation said).
  QString status_text() const;

  int current_scan() const;
  VoxelSource voxel_source() const { return source_; }
  const Sequence* sequence() const;
  const OccupancyGrid* shown_grid() const { return grid_loaded_ ? &grid_ : nullptr; }
  SceneView* scene_view() const { return scene_view_; }
  ImageView* image_view() const;
  QListWidget* scan_list() const;
  QTreeWidget* legend() const;
  QString properties_text() const;

 private:
  void show_scan_holder(size_t scan);
  // main_window_actions.cpp
  void declare_actions();
  void declare_file_actions();
  void declare_edit_actions();
  void declare_view_actions();
  void declare_pipeline_actions();
  void update_recent_menu();
  void show_shortcuts();
  // main_window_dataset.cpp
  void build_dataset_bar();
  std::optional<QString> open_single_sequence(const QString& folder, bool interactive);
  std::optional<QString> open_labels_folder(const QString& folder, bool interactive);
  std::optional<QString> refused(const QString& title, const QString& message, bool interactive);
  void after_sequence_opened(const QString& folder);
  void after_labels_opened(bool interactive);
  // The labels folder's per-scan CSV (eval --per-scan) beside each scan's name.
  void show_per_scan_scores();
  QString not_editable() const;
  // main_window_editing.cpp
  bool settle_unsaved_edits(bool interactive = true);
  void offer_recovery(LabelEditor::Resumed resumed);
  void on_edited(size_t scan);
  void on_journal_failed(const QString& message);
  void choose_save_as();
  void update_edit_context();
  // main_window.cpp
  void build_docks();
  QDockWidget* add_dock(const QString& title, const char* name, QWidget* widget, Qt::DockWidgetArea area);
  void step(int delta);
  void toggle_play();
  void update_title();
  void load_grid();
  void show_layer(const LayerView& view, const VoxelLayer& layer);
  void show_compare_grid();
  void update_legend();
  void update_overlay(const Scan& scan, const std::vector<ImagePoint>& projected);
  void update_overlay();  // the current scan's
  void apply_legend_filter();
  VoxelFilter legend_filter() const;
  void update_world_layers();
  void report(const QString& what, const QString& error);
  void notify(const QString& title, const QString& text);
  void closeEvent(QCloseEvent* event) override;

  StudioSession* session_ = nullptr;
  ActionRegistry* actions_ = nullptr;
  LabelEditor* editor_ = nullptr;
  EditTools* edit_tools_ = nullptr;
  BackgroundJob* job_ = nullptr;
  PipelineController* pipeline_ = nullptr;
  OffoccController* offocc_ = nullptr;
  SceneView* scene_view_ = nullptr;
  SceneView* compare_view_ = nullptr;
  SequencePanel* sequence_panel_ = nullptr;
  CameraPanel* camera_panel_ = nullptr;
  ClassPanel* class_panel_ = nullptr;
  ClipPanel* clip_panel_ = nullptr;
  ReviewPanel* review_panel_ = nullptr;
  QLabel* properties_ = nullptr;
  QLabel* status_ = nullptr;
  QPushButton* save_as_button_ = nullptr;
  QTimer* play_timer_ = nullptr;
  QComboBox* sequence_chooser_ = nullptr;
  bool can_review();
  bool give_verdict(const ScanVerdict& verdict);
  bool in_review_sample(int scan) const;
  void show_scan_statuses();
  std::string review_user_ = review_user();
  std::set<int> review_sample_;  // empty: every scan
  ReviewFilter review_filter_ = ReviewFilter::All;
  qint64 last_activity_ms_ = -1, pending_review_ms_ = 0;
  bool eventFilter(QObject* watched, QEvent* event) override;
  // Scans without unsaved edits the label editor keeps (setting studio/edited_scans_kept).
  size_t edited_scans_kept_ = 20;
  QToolBar* dataset_bar_ = nullptr;

  VoxelSource source_ = VoxelSource::Truth;
  OccupancyGrid grid_, compare_grid_;
  bool grid_loaded_ = false;
  std::optional<VoteSideFile> vote_;
  // The current scan's visibility masks: the shown grid's own, else the
  // labels folder's (NNNNNN_masks.npz), read only when asked for (the hide
  // toggle, a click) and once per scan shown; null: none known.
  const OccupancyGrid* scan_masks();
  std::optional<OccupancyGrid> labels_masks_;
  bool labels_masks_read_ = false;
  bool hide_unobserved_ = false;
  void hide_unobserved_voxels();
  bool compare_ = false;
  bool overlay_ = true;
  std::unique_ptr<ScanCache> scan_cache_;
  // The pipeline's window layers (--save-intermediate): the folder each view holds.
  std::optional<std::filesystem::path> world_folder_, compare_world_folder_;
};

}  // namespace wildocc
