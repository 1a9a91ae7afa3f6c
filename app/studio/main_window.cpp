#include "app/studio/main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QDockWidget>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QApplication>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTableWidget>
#include <QTimer>
#include <QUndoView>

#include "app/studio/actions/action_registry.h"
#include "app/studio/counted.h"
#include "app/studio/edit_tools.h"
#include "app/studio/jobs/offocc_controller.h"
#include "app/studio/jobs/pipeline_controller.h"
#include "app/studio/label_editor.h"
#include "app/studio/layers/window_layers.h"
#include "app/studio/panels/camera_panel.h"
#include "app/studio/panels/class_panel.h"
#include "app/studio/panels/history_clicks.h"
#include "app/studio/panels/review_panel.h"
#include "app/studio/panels/sequence_panel.h"
#include "app/studio/session/scan_cache.h"
#include "app/studio/session/studio_session.h"
#include "core/grid/observed_voxels.h"
#include "core/rellis/projection.h"
#include "widgets/jobs/background_job.h"
#include "widgets/views/image_view.h"
#include "widgets/views/scene_view.h"

namespace wildocc {
namespace fs = std::filesystem;

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  edited_scans_kept_ = static_cast<size_t>(std::max(1, QSettings().value("studio/edited_scans_kept", 20).toInt()));
  qApp->installEventFilter(this);  // review time: every key, click and wheel turn (record_activity)
  auto* views = new QSplitter(this);
  scene_view_ = new SceneView(views);
  compare_view_ = new SceneView(views);
  views->addWidget(scene_view_);
  views->addWidget(compare_view_);
  compare_view_->hide();
  scene_view_->link_camera(*compare_view_);
  setCentralWidget(views);
  status_ = new QLabel(this);
  status_->setObjectName("status");
  statusBar()->addWidget(status_, 1);
  play_timer_ = new QTimer(this);
  play_timer_->setInterval(100);  // 10 Hz, the LiDAR's rate
  connect(play_timer_, &QTimer::timeout, this, [this] {
    if (sequence() && current_scan() + 1 < static_cast<int>(sequence()->size()))
      step(+1);
    else
      toggle_play();
  });
  connect(scene_view_, &SceneView::voxel_picked, this, &MainWindow::pick_voxel);
  job_ = new BackgroundJob(this);
  editor_ = new LabelEditor(this);
  session_ = new StudioSession(*editor_, this);
  scan_cache_ = std::make_unique<ScanCache>();
  session_->set_prompt([this](size_t scans) {
    const auto answer = QMessageBox::question(
        this, tr("Unsaved edits"),
        (scans == 1 ? tr("1 scan has unsaved label edits. Save it?")
                    : tr("%1 scans have unsaved label edits. Save them?").arg(scans)),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    return answer == QMessageBox::Save      ? StudioSession::Answer::Save
           : answer == QMessageBox::Discard ? StudioSession::Answer::Discard
                                            : StudioSession::Answer::Cancel;
  });
  pipeline_ = new PipelineController(*session_, *job_, this);
  offocc_ = new OffoccController(*session_, *job_, this);
  connect(editor_, &LabelEditor::changed, this, &MainWindow::on_edited);
  connect(editor_, &LabelEditor::dirty_changed, this, [this](bool dirty) {
    setWindowModified(dirty);
    actions_->update_enabled();
  });
  connect(editor_, &LabelEditor::journal_failed, this, &MainWindow::on_journal_failed);
  connect(editor_, &LabelEditor::lock_notice, this, [this](const QString& message) {
    status_->setText(message);
    notify(tr("Scan locks"), message);
  });
  edit_tools_ = new EditTools(*scene_view_, *editor_, this);
  edit_tools_->set_prediction_source([this]() -> const OccupancyGrid* {
    return session_->has_scan() ? offocc_->prediction(static_cast<size_t>(current_scan())) : nullptr;
  });
  connect(edit_tools_, &EditTools::message, status_, &QLabel::setText);
  actions_ =
      new ActionRegistry(*this, [this](const QString& what, const QString& error) { report(what, error); });
  build_docks();
  declare_actions();
  build_dataset_bar();
  update_title();
  resize(1280, 800);
}

MainWindow::~MainWindow() = default;

// Every failure that reaches a slot ends here: said in the status bar, and in
// a dialog when the window is on screen. The studio and the edits stay.
void MainWindow::report(const QString& what, const QString& error) {
  status_->setText(tr("%1 failed: %2").arg(what, error));
  notify(tr("WildOcc Studio"), status_->text());
}

// A box beside the window that does not block it: the user reads it while
// the studio (and their edits) carry on.
void MainWindow::notify(const QString& title, const QString& text) {
  if (!isVisible()) return;
  auto* box = new QMessageBox(QMessageBox::Warning, title, text, QMessageBox::Ok, this);
  box->setObjectName("notification");
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->setModal(false);
  connect(box, &QMessageBox::finished, this,
          [this] { scene_view_->setFocus(); });  // keys go back to the 3D view
  box->show();
}

QDockWidget* MainWindow::add_dock(const QString& title, const char* name, QWidget* widget,
                                  Qt::DockWidgetArea area) {
  auto* dock = new QDockWidget(title, this);
  dock->setObjectName(name);
  dock->setWidget(widget);
  addDockWidget(area, dock);
  return dock;
}

void MainWindow::build_docks() {
  sequence_panel_ = new SequencePanel(this);
  connect(sequence_panel_, &SequencePanel::scan_chosen, this, [this](int row) {
    if (row != current_scan()) show_scan(row);
  });
  QDockWidget* sequence_dock = add_dock(tr("Sequence"), "sequence", sequence_panel_, Qt::LeftDockWidgetArea);
  camera_panel_ = new CameraPanel(this);
  QDockWidget* camera_dock = add_dock(tr("Camera"), "camera", camera_panel_, Qt::RightDockWidgetArea);
  class_panel_ = new ClassPanel(this);
  connect(class_panel_, &ClassPanel::filter_changed, this, &MainWindow::apply_legend_filter);
  add_dock(tr("Classes"), "legend", class_panel_, Qt::RightDockWidgetArea);
  properties_ = new QLabel(tr("Click a voxel to see its properties."), this);
  properties_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  properties_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  properties_->setMargin(6);
  // Wrapped, and never wider than the dock: a long first pick used to widen the
  // dock by ~200 px and move the 3D view under the cursor.
  properties_->setWordWrap(true);
  properties_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  add_dock(tr("Properties"), "properties", properties_, Qt::LeftDockWidgetArea);
  clip_panel_ = new ClipPanel(this);
  connect(clip_panel_, &ClipPanel::box_changed, this, [this] {
    apply_legend_filter();
    if (session_->has_scan())
      scene_view_->set_guides(scan_guides(*sequence(), session_->grid_spec(),
                                          static_cast<size_t>(current_scan()), clip_panel_->clip_box()));
  });
  connect(clip_panel_, &ClipPanel::relabel_requested, this, [this] { edit_box(false); });
  connect(clip_panel_, &ClipPanel::clear_requested, this, [this] { edit_box(true); });
  connect(clip_panel_, &ClipPanel::accept_prediction_requested, this, [this] { accept_prediction_in_box(); });
  add_dock(tr("Clipping box"), "clip", clip_panel_, Qt::LeftDockWidgetArea);
  add_dock(tr("Edit"), "edit", edit_tools_, Qt::LeftDockWidgetArea);
  auto* history = new QUndoView(editor_->undo_stack(), this);
  history->setEmptyLabel(tr("<opened>"));
  history->setFocusPolicy(Qt::NoFocus);
  new HistoryClicks(history, *editor_, [this](const QString& message) { status_->setText(message); });
  QDockWidget* history_dock = add_dock(tr("Undo history"), "history", history, Qt::RightDockWidgetArea);
  review_panel_ = new ReviewPanel(this);
  connect(review_panel_, &ReviewPanel::voxel_chosen, this, [this](const VoxelIndex& v) {
    scene_view_->fly_to(session_->grid_spec().center(v[0], v[1], v[2]));
    if (session_->has_scan())  // the voxel under review, boxed in the view
      scene_view_->set_guides(scan_guides(*sequence(), session_->grid_spec(),
                                          static_cast<size_t>(current_scan()), clip_panel_->clip_box(), v));
    pick_voxel(v);
  });
  connect(review_panel_, &ReviewPanel::progress_not_saved, this, [this](const QString& message) {
    status_->setText(
        tr("review progress not saved (kept in memory, tried again at the next mark): %1").arg(message));
  });
  QDockWidget* review_dock = add_dock(tr("Review queue"), "review", review_panel_, Qt::RightDockWidgetArea);
  tabifyDockWidget(history_dock, review_dock);
  QDockWidget* iou_dock =
      add_dock(tr("OFFOcc IoU"), "offocc", offocc_->build_table(this), Qt::RightDockWidgetArea);
  tabifyDockWidget(review_dock, iou_dock);
  connect(offocc_, &OffoccController::prediction_added, this, [this](size_t scan) {
    if (static_cast<int>(scan) == current_scan()) set_voxel_source(VoxelSource::PredictionDiff);
  });
  connect(offocc_, &OffoccController::highlight_changed, this, [this] {
    if (source_ == VoxelSource::PredictionDiff)
      load_grid();
    else
      set_voxel_source(VoxelSource::PredictionDiff);
  });
  connect(offocc_, &OffoccController::failed, this, [this](const QString& message, bool cancelled) {
    status_->setText(message);
    if (!cancelled) notify(tr("OFFOcc failed"), message);
  });
  resizeDocks({sequence_dock, camera_dock}, {200, 420}, Qt::Horizontal);
}

void MainWindow::set_coloring(CloudColoring coloring) {
  for (int m = 0; m < 4; ++m)
    if (QAction* a = actions_->find(QString("view.coloring.%1").arg(m)))
      a->setChecked(m == static_cast<int>(coloring));
  scene_view_->set_coloring(coloring);
  compare_view_->set_coloring(coloring);
}

void MainWindow::set_clip_box(std::optional<std::pair<VoxelIndex, VoxelIndex>> box) {
  clip_panel_->set_box(box);
}
void MainWindow::set_z_slice(int k) {
  class_panel_->set_z_slice(k);
}

void MainWindow::set_voxel_source(VoxelSource source) {
  source_ = source;
  for (const auto& layer : voxel_layers())
    if (QAction* a = actions_->find("layers.voxels." + layer->id())) a->setChecked(layer->source() == source);
  show_scan(current_scan());
}

// The current layer's grid, built by its VoxelLayer; a file that fails to
// read is reported and nothing is shown (the studio stays usable).
void MainWindow::load_grid() {
  const VoxelLayer& layer = voxel_layer(source_);
  LayerView view;
  try {
    view = layer.build({*session_, *editor_, offocc_->predictions(), offocc_->highlight()});
  } catch (const std::exception& e) {
    view.status = QString::fromStdString(e.what());
  }
  labels_masks_.reset();
  labels_masks_read_ = false;
  show_layer(view, layer);
  if (compare_) show_compare_grid();
  update_legend();
}

const OccupancyGrid* MainWindow::scan_masks() {
  if (grid_loaded_ && !grid_.masks().empty() && !voxel_layer(source_).shows_kinds()) return &grid_;
  if (!labels_masks_read_) {
    labels_masks_read_ = true;
    try {
      if (auto labels = session_->read_grid(VoxelSource::Labels); labels && !labels->masks().empty())
        labels_masks_ = std::move(*labels);
    } catch (const std::exception&) {
      // No masks known: nothing hidden, Properties says nothing of them. The layer reported its own read.
    }
  }
  return labels_masks_ ? &*labels_masks_ : nullptr;
}

// Only with the toggle on, and only for a grid of the scan's cells (not a
// layer's grid the masks do not fit).
void MainWindow::hide_unobserved_voxels() {
  if (!hide_unobserved_ || !grid_loaded_) return;
  const OccupancyGrid* masks = scan_masks();
  if (!masks || masks->size() != grid_.size()) return;
  if (const auto observed = observed_voxels(*masks)) hide_unobserved(grid_, *observed);
}

void MainWindow::set_hide_unobserved(bool on) {
  hide_unobserved_ = on;
  if (QAction* a = actions_->find("view.hide_unobserved")) a->setChecked(on);
  if (session_->has_scan()) load_grid();
}

void MainWindow::show_layer(const LayerView& view, const VoxelLayer& layer) {
  grid_loaded_ = view.grid.has_value();
  if (view.grid) grid_ = *view.grid;
  hide_unobserved_voxels();
  vote_ = view.vote;
  if (!view.status.isEmpty()) status_->setText(view.status);
  if (vote_ && sequence())
    review_panel_->set_scan(sequence()->frame(static_cast<size_t>(current_scan())), vote_,
                            session_->grid_spec());
  else
    review_panel_->clear_scan();
  VoxelFilter filter = legend_filter();
  if (layer.shows_kinds()) filter.visible = VoxelFilter{}.visible;  // the legend filters classes, not kinds
  scene_view_->set_voxel_filter(filter, false);
  const Palette palette =
      layer.shows_causes()       ? error_cause_palette()
      : layer.shows_visibility() ? visibility_palette()
      : layer.shows_kinds()      ? difference_palette()
                            : occupancy_palette(sequence()->ontology());
  scene_view_->show_voxels(grid_loaded_ ? &grid_ : nullptr, session_->grid_spec(), palette);
}

void MainWindow::show_compare_grid() {
  std::optional<OccupancyGrid> other;
  try {
    if (source_ != VoxelSource::None)
      other = session_->read_compare_grid();  // both views follow the layer's on/off
  } catch (const std::exception& e) {
    status_->setText(QString::fromStdString(e.what()));
  }
  if (other) compare_grid_ = std::move(*other);
  compare_view_->set_voxel_filter(legend_filter(), false);
  compare_view_->show_voxels(other ? &compare_grid_ : nullptr, session_->grid_spec(),
                             occupancy_palette(sequence()->ontology()));
}

void MainWindow::set_compare(bool on) {
  compare_ = on;
  if (QAction* a = actions_->find("view.compare")) a->setChecked(on);
  compare_view_->setVisible(on);
  if (on && session_->has_scan()) {
    const auto scan = static_cast<size_t>(current_scan());
    compare_view_->show_scan(sequence()->load_scan(scan), session_->grid_spec(), sequence()->ontology(),
                             static_cast<uint32_t>(scan));
    compare_view_->set_guides(scan_guides(*sequence(), session_->grid_spec(), scan, clip_panel_->clip_box()));
    update_world_layers();
    load_grid();
  }
}

void MainWindow::update_legend() {
  std::optional<std::array<size_t, 256>> counts;
  if (grid_loaded_ && !voxel_layer(source_).shows_kinds()) {
    counts.emplace();
    counts->fill(0);
    for (uint8_t l : grid_.labels()) ++(*counts)[l];
  }
  class_panel_->set_counts(counts);
}

VoxelFilter MainWindow::legend_filter() const {
  VoxelFilter filter = class_panel_->filter();
  if (const auto& box = clip_panel_->clip_box()) {
    filter.box_min = box->first;
    filter.box_max = box->second;
  }
  return filter;
}

void MainWindow::apply_legend_filter() {
  VoxelFilter filter = legend_filter();
  if (voxel_layer(source_).shows_kinds()) filter.visible = VoxelFilter{}.visible;
  scene_view_->set_voxel_filter(filter);
  if (compare_) compare_view_->set_voxel_filter(legend_filter());
}

void MainWindow::update_overlay(const Scan& scan, const std::vector<ImagePoint>& projected) {
  std::vector<QPointF> points;
  std::vector<QColor> colors;
  // Without the camera's calibration there is nothing to project with (show_scan says why).
  if (overlay_ && sequence()->calibration().camera_ready()) {
    points.reserve(projected.size());
    colors.reserve(projected.size());
    for (const ImagePoint& p : projected) {
      points.emplace_back(p.u, p.v);
      const RawClass* cls = scan.labelled ? sequence()->ontology().find_raw(scan.labels[p.source]) : nullptr;
      colors.push_back(cls ? QColor(cls->color[0], cls->color[1], cls->color[2]) : QColor(255, 255, 255));
    }
  }
  image_view()->set_overlay(std::move(points), std::move(colors));
}

void MainWindow::update_overlay() {
  if (!session_->has_scan()) return;
  const auto data = scan_cache_->get(static_cast<size_t>(current_scan()));
  update_overlay(data->scan, data->projected);
}

void MainWindow::show_scan(int index) {
  const Sequence* seq = sequence();
  if (!seq || index < 0 || index >= static_cast<int>(seq->size())) return;
  edit_tools_->finish_stroke();  // a scan switch keeps every edit
  flush_review_time();             // the time spent on the scan left
  session_->set_current_scan(index);
  sequence_panel_->set_current(index);
  const auto i = static_cast<size_t>(index);
  const std::shared_ptr<const ScanData> data = scan_cache_->get(i);
  // The neighbours, read while the user looks at this one.
  if (i + 1 < seq->size()) scan_cache_->prefetch(i + 1);
  if (i > 0) scan_cache_->prefetch(i - 1);
  image_view()->show_image(data->image, data->image_path);
  if (data->error.isEmpty()) {
    const Scan& scan = data->scan;
    const auto guides = scan_guides(*seq, session_->grid_spec(), i, clip_panel_->clip_box());
    scene_view_->show_scan(scan, session_->grid_spec(), seq->ontology(), static_cast<uint32_t>(i));
    scene_view_->set_guides(guides);
    if (compare_) {
      compare_view_->show_scan(scan, session_->grid_spec(), seq->ontology(), static_cast<uint32_t>(i));
      compare_view_->set_guides(guides);
    }
    update_world_layers();
    update_overlay(scan, data->projected);
    QString camera;
    if (!seq->calibration().camera_ready())
      camera = tr(" · camera overlay and frustum off: %1 (wildocc info lists where it was looked for)")
                   .arg(QString::fromStdString(seq->calibration().camera_missing()));
    status_->setText(tr("scan %1 of %2 · %3 points of %4 records%5")
                         .arg(index + 1)
                         .arg(seq->size())
                         .arg(scan.points.size())
                         .arg(scan.record_count)
                         .arg(camera));
  } else {
    status_->setText(data->error);
  }
  QString no_prediction;
  if (!offocc_->load_folder_prediction(i, &no_prediction))
    status_->setText(status_->text() + " · " + no_prediction);
  show_scan_holder(i);
  load_grid();
  // Scans only viewed (or edited and saved) leave the editor beyond the few
  // used last: memory follows the unsaved edits, not the scans viewed.
  editor_->release_unused(edited_scans_kept_);
  offocc_->update_table();
  update_edit_context();
  actions_->update_enabled();
}

// Several labellers on the folder: the scan as saved now (another may have
// saved it since it was read here), and who holds it if not us.
void MainWindow::show_scan_holder(size_t scan) {
  try {
    if (editor_->refresh(scan)) status_->setText(status_->text() + tr(" · saved by another labeller since: reloaded"));
    if (const auto holder = editor_->other_holder(scan))
      status_->setText(status_->text() + tr(" · read-only: being edited by %1").arg(QString::fromStdString(holder->describe())));
  } catch (const std::exception& e) {
    status_->setText(status_->text() + " · " + QString::fromStdString(e.what()));
  }
}

void MainWindow::set_window_layer(int layer, bool on) {
  if (QAction* a = actions_->find(QString("layers.window.%1").arg(layer))) a->setChecked(on);
  update_world_layers();
}

void MainWindow::update_world_layers() {
  if (!session_->has_scan()) return;
  std::array<bool, 4> shown{};
  for (size_t l = 0; l < 4; ++l) shown[l] = actions_->find(QString("layers.window.%1").arg(l))->isChecked();
  const auto scan = static_cast<size_t>(current_scan());
  QString problem = update_window_layers(*scene_view_, *sequence(), session_->grid_spec(), scan,
                                         session_->labels_dir(), world_folder_, shown);
  if (compare_ && session_->compare_dir())
    problem += update_window_layers(*compare_view_, *sequence(), session_->grid_spec(), scan,
                                    session_->compare_dir(), compare_world_folder_, shown);
  if (!problem.isEmpty()) status_->setText(problem);
}

void MainWindow::pick_voxel(const VoxelIndex& v) {
  if (!grid_loaded_ || !grid_.contains(v[0], v[1], v[2])) return;
  const GridSpec& spec = session_->grid_spec();
  const uint8_t label = grid_.at(v[0], v[1], v[2]);
  const OccupancyClass* cls = sequence()->ontology().find_occupancy(label);
  const Eigen::Vector3d c = spec.center(v[0], v[1], v[2]);
  QString text = tr("voxel (%1, %2, %3)\ncentre (%4, %5, %6) m, ego frame\nclass %7 (%8)")
                     .arg(v[0])
                     .arg(v[1])
                     .arg(v[2])
                     .arg(c.x(), 0, 'f', 2)
                     .arg(c.y(), 0, 'f', 2)
                     .arg(c.z(), 0, 'f', 2)
                     .arg(cls ? QString::fromStdString(cls->name) : "?")
                     .arg(label);
  if (vote_)
    if (const long r = vote_->row_of(static_cast<uint32_t>(spec.linear_index(v[0], v[1], v[2]))); r >= 0)
      text += tr("\nvote confidence %1\nnearest point %2 m")
                  .arg(vote_->confidence[static_cast<size_t>(r)], 0, 'f', 2)
                  .arg(vote_->nearest_distance[static_cast<size_t>(r)], 0, 'f', 3);
  if (const OccupancyGrid* masks = scan_masks(); masks && masks->size() == grid_.size())
    text += tr("\nobserved by %1").arg(QString::fromStdString(observed_by(*masks, spec.linear_index(v[0], v[1], v[2]))));
  properties_->setText(text);
}

QString MainWindow::properties_text() const {
  return properties_->text();
}
QString MainWindow::status_text() const {
  return status_->text();
}
int MainWindow::current_scan() const {
  return session_->current_scan();
}
const Sequence* MainWindow::sequence() const {
  return session_->sequence();
}
ImageView* MainWindow::image_view() const {
  return camera_panel_->image_view();
}
QListWidget* MainWindow::scan_list() const {
  return sequence_panel_->list();
}
QTreeWidget* MainWindow::legend() const {
  return class_panel_->legend();
}
QString MainWindow::cache_folder() const {
  return session_->cache_folder();
}
QString MainWindow::shortcuts_text() const {
  return actions_->shortcut_table();
}

void MainWindow::step(int delta) {
  if (sequence()) show_scan(std::clamp(current_scan() + delta, 0, static_cast<int>(sequence()->size()) - 1));
}

void MainWindow::toggle_play() {
  if (play_timer_->isActive())
    play_timer_->stop();
  else if (sequence())
    play_timer_->start();
}

void MainWindow::update_title() {
  // [*]: Qt shows the dirty marker there while there are unsaved edits.
  const QString read_only = session_->read_only_reason() ? tr(" (read-only)") : QString();
  const QString labels =
      session_->labels_dir()
          ? tr(" — labels %1%2").arg(QString::fromStdString(session_->labels_dir()->string()), read_only)
          : QString();
  setWindowTitle(
      sequence()
          ? tr("%1[*]%2 — WildOcc Studio").arg(QString::fromStdString(sequence()->root().string()), labels)
          : tr("WildOcc Studio[*]"));
}

QStringList MainWindow::recent_sequences() const {
  return QSettings().value("recent_sequences").toStringList();
}

void MainWindow::restore_settings() {
  QSettings settings;
  restoreGeometry(settings.value("window/geometry").toByteArray());
  restoreState(settings.value("window/state").toByteArray());
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!settle_unsaved_edits()) {
    event->ignore();
    return;
  }
  if (job_->running()) {
    job_->cancel();
    job_->wait();
  }
  flush_review_time();
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  QMainWindow::closeEvent(event);
}

}  // namespace wildocc
