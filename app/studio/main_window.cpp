#include "app/studio/main_window.h"

#include <QAction>
#include <QCheckBox>
#include <QCloseEvent>
#include <QCryptographicHash>
#include <QFormLayout>
#include <QSpinBox>
#include <QStandardPaths>
#include <QActionGroup>
#include <QDockWidget>
#include <QFileDialog>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QSlider>
#include <QSplitter>
#include <QStatusBar>
#include <QTimer>
#include <QTreeWidget>
#include <QHBoxLayout>
#include <QVBoxLayout>
#include <algorithm>

#include "core/common/error.h"
#include "core/formats/npz.h"
#include "core/formats/labels_folder.h"
#include "core/rellis/dataset.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/grid_diff.h"
#include "core/pipeline/generate.h"
#include "widgets/views/scene_layers.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "core/rellis/projection.h"
#include "widgets/views/image_view.h"
#include "widgets/views/scene_view.h"
#include "widgets/jobs/background_job.h"
#include "app/studio/edit_tools.h"
#include "app/studio/label_editor.h"
#include "core/editing/edited_labels.h"
#include "core/editing/voxel_selection.h"
#include <QUndoStack>
#include <QTableWidget>
#include <cmath>
#include "core/metrics/confusion.h"
#ifdef WILDOCC_HAVE_TORCH
#include "core/offocc/offocc_engine.h"
#endif
#include <QUndoView>
#include <QPushButton>
#include "core/common/progress.h"
#include "core/rellis/sequence.h"

namespace wildocc {
namespace fs = std::filesystem;

namespace {
constexpr const char* kTruthDir = "wildocc_truth";

QColor to_qcolor(const Rgb& c) { return QColor(c[0], c[1], c[2]); }
}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  auto* views = new QSplitter(this);
  scene_view_ = new SceneView(views);
  compare_view_ = new SceneView(views);
  views->addWidget(scene_view_);
  views->addWidget(compare_view_);
  compare_view_->hide();
  scene_view_->link_camera(*compare_view_);
  setCentralWidget(views);
  status_ = new QLabel(this);
  statusBar()->addWidget(status_, 1);
  play_timer_ = new QTimer(this);
  play_timer_->setInterval(100);  // 10 Hz, the LiDAR's rate
  connect(play_timer_, &QTimer::timeout, this, [this] {
    if (sequence_ && current_ + 1 < static_cast<int>(sequence_->size())) step(+1);
    else toggle_play();
  });
  connect(scene_view_, &SceneView::voxel_picked, this, &MainWindow::pick_voxel);
  job_ = new BackgroundJob(this);
  editor_ = new LabelEditor(this);
  connect(editor_, &LabelEditor::changed, this, &MainWindow::on_edited);
  connect(editor_, &LabelEditor::dirty_changed, this, [this](bool dirty) { setWindowModified(dirty); });
  connect(editor_, &LabelEditor::journal_failed, this, [this](const QString& message) {
    status_->setText(tr("Unsaved edits are NOT journaled (%1): they are kept in memory; save with Ctrl+S").arg(message));
  });
  edit_tools_ = new EditTools(*scene_view_, *editor_, this);
  build_docks();
  build_actions();
  build_dataset_bar();
  update_title();
  resize(1280, 800);
}

MainWindow::~MainWindow() = default;

void MainWindow::build_actions() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open sequence…"), this, &MainWindow::choose_sequence);
  open->setShortcut(QKeySequence::Open);
  QAction* open_labels = file->addAction(tr("Open &labels folder…"), this, &MainWindow::choose_labels);
  open_labels->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_O));
  file->addAction(tr("Open labels folder to &compare…"), this, [this] {
    const QString folder = QFileDialog::getExistingDirectory(this, tr("Open a second folder of WildOcc .npy grids"));
    if (!folder.isEmpty()) open_compare_labels(folder);
  });
  recent_menu_ = file->addMenu(tr("&Recent sequences"));
  update_recent_menu();
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

  QMenu* edit = menuBar()->addMenu(tr("&Edit"));
  build_edit_actions(edit);

  QMenu* scans = menuBar()->addMenu(tr("&Scans"));
  QAction* next = scans->addAction(tr("&Next scan"), this, [this] { step(+1); });
  next->setShortcuts({QKeySequence(Qt::Key_Right), QKeySequence(Qt::Key_PageDown)});
  QAction* previous = scans->addAction(tr("&Previous scan"), this, [this] { step(-1); });
  previous->setShortcuts({QKeySequence(Qt::Key_Left), QKeySequence(Qt::Key_PageUp)});
  QAction* first = scans->addAction(tr("&First scan"), this, [this] { show_scan(0); });
  first->setShortcut(Qt::Key_Home);
  QAction* last = scans->addAction(tr("&Last scan"), this, [this] {
    if (sequence_) show_scan(static_cast<int>(sequence_->size()) - 1);
  });
  last->setShortcut(Qt::Key_End);
  play_action_ = scans->addAction(tr("&Play / pause"), this, &MainWindow::toggle_play);
  play_action_->setShortcut(Qt::Key_Space);

  QMenu* layers = menuBar()->addMenu(tr("&Layers"));
  QAction* points = layers->addAction(tr("Scan &points"), scene_view_, &SceneView::set_points_visible);
  points->setCheckable(true);
  points->setChecked(true);
  points->setShortcut(Qt::Key_P);
  layers->addSeparator();
  auto* sources = new QActionGroup(this);
  const std::tuple<const char*, VoxelSource, Qt::Key> voxel_layers[] = {
      {"Voxels: &truth", VoxelSource::Truth, Qt::Key_T},
      {"Voxels: generated &labels", VoxelSource::Labels, Qt::Key_L},
      {"Voxels: &difference, labels against truth", VoxelSource::Difference, Qt::Key_D},
      {"Voxels: &none", VoxelSource::None, Qt::Key_N},
      {"Voxels: &edits against the automatic grid", VoxelSource::Edits, Qt::Key_Z},
      {"Voxels: OFFOcc &prediction", VoxelSource::Prediction, Qt::Key_Q},
      {"Voxels: prediction against ground truth (TP grey, FN red, FP blue, wrong class yellow)", VoxelSource::PredictionDiff, Qt::Key_H}};
  for (const auto& [label, source, key] : voxel_layers) {
    QAction* a = layers->addAction(tr(label), this, [this, s = source] { set_voxel_source(s); });
    a->setCheckable(true);
    a->setChecked(source == source_);
    a->setShortcut(key);
    a->setData(static_cast<int>(source));
    sources->addAction(a);
    source_actions_.push_back(a);
  }
  layers->addSeparator();
  QAction* overlay = layers->addAction(tr("Points on the camera &image"), this, [this](bool on) {
    overlay_ = on;
    show_scan(current_);
  });
  overlay->setCheckable(true);
  overlay->setChecked(true);
  overlay->setShortcut(Qt::Key_O);
  layers->addSeparator();
  const std::tuple<const char*, Qt::Key> world_layers[] = {{"Window: &aggregated cloud", Qt::Key_A},
                                                           {"Window: &ground mesh (coarse)", Qt::Key_G},
                                                           {"Window: non-ground mesh (&fine)", Qt::Key_F},
                                                           {"Window: &whole-scene mesh", Qt::Key_W}};
  for (size_t l = 0; l < world_actions_.size(); ++l) {
    const auto& [label, key] = world_layers[l];
    world_actions_[l] = layers->addAction(tr(label), this, [this] { update_world_layers(); });
    world_actions_[l]->setCheckable(true);
    world_actions_[l]->setShortcut(key);
    world_actions_[l]->setToolTip(tr("needs a labels folder written with wildocc generate --save-intermediate"));
  }
  layers->addSeparator();
  QAction* guides = layers->addAction(tr("&Trajectory and camera frustum"), scene_view_, &SceneView::set_guides_visible);
  guides->setCheckable(true);
  guides->setChecked(true);
  guides->setShortcut(Qt::Key_J);

  QMenu* view = menuBar()->addMenu(tr("&View"));
  auto* coloring = new QActionGroup(this);
  const std::pair<const char*, CloudColoring> modes[] = {
      {"Colour by &class", CloudColoring::Class}, {"Colour by &intensity", CloudColoring::Intensity},
      {"Colour by &height", CloudColoring::Height}, {"Colour by &source scan (aggregated cloud)", CloudColoring::SourceScan}};
  int n = 1;
  std::vector<QAction*> all{open, open_labels, quit, next, previous, first, last, play_action_, points, overlay, guides};
  for (const auto& [label, mode] : modes) {
    QAction* a = view->addAction(tr(label), this, [this, mode = mode] { set_coloring(mode); });
    a->setData(static_cast<int>(mode));
    coloring_actions_.push_back(a);
    a->setCheckable(true);
    a->setChecked(mode == CloudColoring::Class);
    a->setShortcut(QKeySequence(Qt::ALT | static_cast<Qt::Key>(Qt::Key_0 + n++)));
    coloring->addAction(a);
    all.push_back(a);
  }
  view->addSeparator();
  compare_action_ = view->addAction(tr("&Compare side by side (truth, or a second labels folder)"), this, &MainWindow::set_compare);
  compare_action_->setCheckable(true);
  compare_action_->setShortcut(Qt::Key_C);
  all.push_back(compare_action_);
  QAction* reset = view->addAction(tr("&Reset camera"), scene_view_, &SceneView::reset_camera);
  reset->setShortcut(Qt::Key_R);
  all.push_back(reset);
  QAction* clip = view->addAction(tr("Clip to &box (see the Clipping box panel)"), this, [this] { clip_check_->toggle(); });
  clip->setShortcut(Qt::Key_B);
  all.push_back(clip);

  QMenu* pipeline = menuBar()->addMenu(tr("&Pipeline"));
  QAction* generate = pipeline->addAction(tr("&Generate ground truth for this scan's window"), this, [this] { generate_current_window(); });
  generate->setShortcut(QKeySequence(Qt::CTRL | Qt::Key_G));
  generate->setToolTip(tr("Runs wildocc generate for the window holding this scan, in the background; results are cached"));
  all.push_back(generate);
  QAction* offocc = pipeline->addAction(tr("Run &OFFOcc on this scan"), this, [this] { run_offocc(); });
  offocc->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_P));
  all.push_back(offocc);
  pipeline->addAction(tr("Choose OFFOcc c&heckpoint…"), this, [this] {
    const QString folder = QFileDialog::getExistingDirectory(this, tr("OFFOcc checkpoint folder (wildocc train --out)"),
                                                             QSettings().value("offocc/checkpoint").toString());
    if (!folder.isEmpty()) set_offocc_checkpoint(folder);
  });
  pipeline->addAction(tr("Choose pipeline &config…"), this, [this] {
    const QString file = QFileDialog::getOpenFileName(this, tr("Ground-truth config (YAML, as resources/configs/generate.yaml)"),
                                                      QSettings().value("pipeline/config").toString(), tr("YAML (*.yaml *.yml)"));
    if (!file.isEmpty()) QSettings().setValue("pipeline/config", file);
  });
  QMenu* help = menuBar()->addMenu(tr("&Help"));
  QAction* shortcuts = help->addAction(tr("&Shortcuts"), this, &MainWindow::show_shortcuts);
  shortcuts->setShortcut(QKeySequence::HelpContents);
  all.push_back(shortcuts);
  for (QAction* a : source_actions_) all.push_back(a);
  for (QAction* a : world_actions_) all.push_back(a);
  for (QAction* a : all) addAction(a);
}

void MainWindow::show_shortcuts() {
  QString text = "<table>";
  for (QAction* menu : menuBar()->actions())
    for (QAction* a : menu->menu()->actions())
      if (!a->isSeparator())
        text += QString("<tr><td>%1</td><td>&nbsp;&nbsp;<b>%2</b></td></tr>")
                    .arg(a->text().remove('&'), a->shortcut().toString(QKeySequence::NativeText));
  QMessageBox::information(this, tr("Shortcuts"), text + "</table>");
}

void MainWindow::build_docks() {
  auto* panel = new QWidget(this);
  auto* layout = new QVBoxLayout(panel);
  scan_list_ = new QListWidget(panel);
  timeline_ = new QSlider(Qt::Horizontal, panel);
  // Arrow keys step through scans wherever the focus is; the list and the
  // slider would otherwise take them.
  scan_list_->setFocusPolicy(Qt::NoFocus);
  timeline_->setFocusPolicy(Qt::NoFocus);
  layout->addWidget(scan_list_);
  layout->addWidget(timeline_);
  auto* sequence_dock = new QDockWidget(tr("Sequence"), this);
  sequence_dock->setObjectName("sequence");
  sequence_dock->setWidget(panel);
  addDockWidget(Qt::LeftDockWidgetArea, sequence_dock);
  connect(scan_list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0 && row != current_) show_scan(row);
  });
  connect(timeline_, &QSlider::valueChanged, this, [this](int value) {
    if (value != current_) show_scan(value);
  });

  auto* camera_panel = new QWidget(this);
  auto* camera_layout = new QVBoxLayout(camera_panel);
  image_view_ = new ImageView(camera_panel);
  opacity_ = new QSlider(Qt::Horizontal, camera_panel);
  opacity_->setRange(0, 100);
  opacity_->setValue(80);
  opacity_->setFocusPolicy(Qt::NoFocus);
  opacity_->setToolTip(tr("Opacity of the projected points"));
  connect(opacity_, &QSlider::valueChanged, this, [this](int v) { image_view_->set_overlay_opacity(v / 100.0); });
  camera_layout->addWidget(image_view_, 1);
  camera_layout->addWidget(opacity_);
  auto* camera_dock = new QDockWidget(tr("Camera"), this);
  camera_dock->setObjectName("camera");
  camera_dock->setWidget(camera_panel);
  addDockWidget(Qt::RightDockWidgetArea, camera_dock);

  legend_ = new QTreeWidget(this);
  legend_->setHeaderLabels({tr("class"), tr("voxels"), tr("lock")});
  legend_->setRootIsDecorated(false);
  legend_->setFocusPolicy(Qt::NoFocus);
  for (const auto& cls : Ontology::default_ontology().occupancy_classes()) {
    if (cls.id == kEmpty || cls.id == kIgnore) continue;
    auto* item = new QTreeWidgetItem(legend_, {QString::fromStdString(cls.name), "0"});
    item->setData(0, Qt::UserRole, cls.id);
    item->setCheckState(0, Qt::Checked);
    item->setCheckState(2, Qt::Unchecked);
    item->setToolTip(2, tr("locked classes are never overwritten by an edit"));
    QPixmap swatch(12, 12);
    swatch.fill(to_qcolor(cls.color));
    item->setIcon(0, QIcon(swatch));
  }
  connect(legend_, &QTreeWidget::itemChanged, this, [this] { apply_legend_filter(); });
  auto* legend_panel = new QWidget(this);
  auto* legend_layout = new QVBoxLayout(legend_panel);
  legend_layout->setContentsMargins(0, 0, 0, 0);
  legend_layout->addWidget(legend_, 1);
  auto* slice_label = new QLabel(tr("z-slice: all layers"), legend_panel);
  z_slider_ = new QSlider(Qt::Horizontal, legend_panel);
  z_slider_->setFocusPolicy(Qt::NoFocus);
  z_slider_->setRange(0, grid_spec_.dims[2] - 1);
  z_slider_->setValue(grid_spec_.dims[2] - 1);
  z_slider_->setToolTip(tr("Hide voxels above this layer"));
  connect(z_slider_, &QSlider::valueChanged, this, [this, slice_label](int k) {
    const bool all = k >= z_slider_->maximum();
    slice_label->setText(all ? tr("z-slice: all layers") : tr("z-slice: layers 0–%1 (z < %2 m)").arg(k).arg(grid_spec_.min.z() + (k + 1) * grid_spec_.voxel_size, 0, 'f', 1));
    z_slice_ = all ? -1 : k;
    apply_legend_filter();
  });
  legend_layout->addWidget(slice_label);
  legend_layout->addWidget(z_slider_);
  auto* legend_dock = new QDockWidget(tr("Classes"), this);
  legend_dock->setObjectName("legend");
  legend_dock->setWidget(legend_panel);
  addDockWidget(Qt::RightDockWidgetArea, legend_dock);

  properties_ = new QLabel(tr("Click a voxel to see its properties."), this);
  properties_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  properties_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  properties_->setMargin(6);
  auto* properties_dock = new QDockWidget(tr("Properties"), this);
  properties_dock->setObjectName("properties");
  properties_dock->setWidget(properties_);
  addDockWidget(Qt::LeftDockWidgetArea, properties_dock);
  build_clip_dock();
  build_edit_docks();
  build_iou_dock();
  resizeDocks({sequence_dock, camera_dock}, {200, 420}, Qt::Horizontal);
}

void MainWindow::build_clip_dock() {
  auto* panel = new QWidget(this);
  auto* form = new QFormLayout(panel);
  clip_check_ = new QCheckBox(tr("Hide voxels outside the box"), panel);
  clip_check_->setFocusPolicy(Qt::NoFocus);
  form->addRow(clip_check_);
  const char* axes[3] = {"i (x)", "j (y)", "k (z)"};
  for (int a = 0; a < 3; ++a) {
    auto* row = new QWidget(panel);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    for (int end = 0; end < 2; ++end) {
      QSpinBox* spin = clip_spins_[static_cast<size_t>(2 * a + end)] = new QSpinBox(row);
      spin->setRange(0, grid_spec_.dims[static_cast<size_t>(a)] - 1);
      spin->setValue(end == 0 ? 0 : grid_spec_.dims[static_cast<size_t>(a)] - 1);
      h->addWidget(spin);
      connect(spin, qOverload<int>(&QSpinBox::valueChanged), this, [this] {
        if (clip_check_->isChecked()) clip_check_->toggled(true);
      });
    }
    form->addRow(tr(axes[a]), row);
  }
  connect(clip_check_, &QCheckBox::toggled, this, [this](bool on) {
    if (!on) {
      clip_box_.reset();
    } else {
      VoxelIndex lo, hi;
      for (size_t a = 0; a < 3; ++a) {
        lo[a] = std::min(clip_spins_[2 * a]->value(), clip_spins_[2 * a + 1]->value());
        hi[a] = std::max(clip_spins_[2 * a]->value(), clip_spins_[2 * a + 1]->value());
      }
      clip_box_ = std::pair{lo, hi};
    }
    apply_legend_filter();
    if (sequence_ && current_ >= 0) scene_view_->set_guides(guides_for(static_cast<size_t>(current_)));
  });
  auto* buttons = new QWidget(panel);
  auto* h = new QHBoxLayout(buttons);
  h->setContentsMargins(0, 0, 0, 0);
  auto* relabel = new QPushButton(tr("Relabel box"), buttons);
  auto* clear = new QPushButton(tr("Clear box"), buttons);
  relabel->setToolTip(tr("The box's voxels take the Edit panel's class (locks and 'only relabel' apply)"));
  for (QPushButton* b : {relabel, clear}) {
    b->setFocusPolicy(Qt::NoFocus);
    h->addWidget(b);
  }
  connect(relabel, &QPushButton::clicked, this, [this] { edit_box(false); });
  connect(clear, &QPushButton::clicked, this, [this] { edit_box(true); });
  form->addRow(buttons);
  auto* dock = new QDockWidget(tr("Clipping box"), this);
  dock->setObjectName("clip");
  dock->setWidget(panel);
  addDockWidget(Qt::LeftDockWidgetArea, dock);
}

void MainWindow::set_coloring(CloudColoring coloring) {
  for (QAction* a : coloring_actions_) a->setChecked(a->data().toInt() == static_cast<int>(coloring));
  scene_view_->set_coloring(coloring);
  compare_view_->set_coloring(coloring);
}

void MainWindow::set_clip_box(std::optional<std::pair<VoxelIndex, VoxelIndex>> box) {
  if (box) {
    for (size_t a = 0; a < 3; ++a) {
      const QSignalBlocker b0(clip_spins_[2 * a]), b1(clip_spins_[2 * a + 1]);
      clip_spins_[2 * a]->setValue(box->first[a]);
      clip_spins_[2 * a + 1]->setValue(box->second[a]);
    }
  }
  if (clip_check_->isChecked() == box.has_value()) clip_check_->toggled(box.has_value());
  else clip_check_->setChecked(box.has_value());
}

std::optional<QString> MainWindow::open_single_sequence(const QString& folder, bool interactive) {
  if (interactive && !settle_unsaved_edits()) return tr("cancelled: unsaved edits");
  try {
    Sequence opened = Sequence::open(folder.toStdString(), Ontology::default_ontology(), open_options_);
    editor_->close();
    sequence_.emplace(std::move(opened));
  } catch (const std::exception& e) {
    const QString message = QString::fromStdString(e.what());
    if (interactive) QMessageBox::critical(this, tr("Cannot open sequence"), message);
    return message;
  }
  const fs::path grid_file = sequence_->root() / kTruthDir / "grid.yaml";
  grid_spec_ = fs::exists(grid_file) ? GridSpec::from_yaml_file(grid_file) : GridSpec::paper_default();
  z_slider_->setRange(0, grid_spec_.dims[2] - 1);
  set_z_slice(-1);
  for (size_t a = 0; a < 3; ++a)
    for (size_t end = 0; end < 2; ++end) clip_spins_[2 * a + end]->setRange(0, grid_spec_.dims[a] - 1);
  QSettings settings;
  settings.setValue("last_sequence", folder);
  QStringList recent = recent_sequences();
  recent.removeAll(folder);
  recent.prepend(folder);
  settings.setValue("recent_sequences", QVariant(recent.mid(0, 8)));
  update_recent_menu();
  labels_dir_.reset();
  compare_dir_.reset();
  world_folder_.reset();
  compare_world_folder_.reset();
  current_ = -1;
  scan_list_->clear();
  for (size_t i = 0; i < sequence_->size(); ++i)
    scan_list_->addItem(QString::fromStdString(layout::frame_name(sequence_->frame(i))));
  timeline_->setRange(0, std::max(0, static_cast<int>(sequence_->size()) - 1));
  if (sequence_->size() > 0) show_scan(0);
  update_title();
  return std::nullopt;
}

std::optional<QString> MainWindow::missing_labels_folder(const QString& folder, bool interactive) {
  if (fs::is_directory(folder.toStdString())) return std::nullopt;
  const QString message = tr("%1: folder does not exist").arg(folder);
  if (interactive) QMessageBox::critical(this, tr("Cannot open labels"), message);
  return message;
}

std::optional<QString> MainWindow::open_labels_folder(const QString& folder, bool interactive) {
  if (auto error = missing_labels_folder(folder, interactive)) return error;
  if (interactive && !settle_unsaved_edits()) return tr("cancelled: unsaved edits");
  const fs::path dir = folder.toStdString();
  LabelsFolder recorded;
  try {
    recorded = read_labels_folder(dir);
  } catch (const std::exception& e) {
    const QString message = QString::fromStdString(e.what());
    if (interactive) QMessageBox::critical(this, tr("Cannot open labels"), message);
    return message;
  }
  labels_dir_ = dir;
  world_folder_.reset();
  labels_format_ = forced_labels_format_.value_or(recorded.format.value_or(OccupancyFormat::WildOcc));
  // wildocc-v1 files carry their own grid (raw os1 frame); they are read into
  // the sequence's grid, the same voxels in the ego frame.
  if (labels_format_ != OccupancyFormat::WildOccV1 && recorded.grid) grid_spec_ = *recorded.grid;
  if (sequence_) editor_->open(*sequence_, dir, grid_spec_, labels_format_);
  if (interactive) offer_recovery();
  set_voxel_source(VoxelSource::Labels);
  return std::nullopt;
}

std::optional<QString> MainWindow::open_compare_labels(const QString& folder, bool interactive) {
  if (auto error = missing_labels_folder(folder, interactive)) return error;
  try {
    compare_format_ = forced_labels_format_.value_or(
        read_labels_folder(folder.toStdString()).format.value_or(OccupancyFormat::WildOcc));
  } catch (const std::exception& e) {
    const QString message = QString::fromStdString(e.what());
    if (interactive) QMessageBox::critical(this, tr("Cannot open labels"), message);
    return message;
  }
  compare_dir_ = fs::path(folder.toStdString());
  compare_world_folder_.reset();
  set_compare(true);
  return std::nullopt;
}

void MainWindow::set_z_slice(int k) {
  z_slice_ = k;
  if (z_slider_) {
    const QSignalBlocker block(z_slider_);
    z_slider_->setValue(k < 0 ? z_slider_->maximum() : k);
  }
  apply_legend_filter();
}

void MainWindow::choose_sequence() {
  const QString start = QSettings().value("last_sequence").toString();
  const QString folder = QFileDialog::getExistingDirectory(this, tr("Open RELLIS-3D sequence"), start);
  if (!folder.isEmpty()) open_sequence(folder);
}

void MainWindow::choose_labels() {
  const QString folder = QFileDialog::getExistingDirectory(this, tr("Open a folder of WildOcc .npy grids"));
  if (!folder.isEmpty()) open_labels(folder);
}

void MainWindow::set_voxel_source(VoxelSource source) {
  source_ = source;
  for (QAction* a : source_actions_) a->setChecked(a->data().toInt() == static_cast<int>(source));
  show_scan(current_);
}

std::optional<fs::path> MainWindow::grid_file(VoxelSource source) const {
  if (!sequence_ || current_ < 0) return std::nullopt;
  const std::string frame = layout::frame_name(sequence_->frame(static_cast<size_t>(current_)));
  if (source == VoxelSource::Truth) return sequence_->root() / kTruthDir / (frame + ".npz");
  if (source == VoxelSource::Labels && labels_dir_) return *labels_dir_ / (frame + ".npy");
  return std::nullopt;
}

std::optional<OccupancyGrid> MainWindow::read_grid(VoxelSource source) {
  if (source == VoxelSource::Labels && editor_->is_open() && current_ >= 0 && editor_->has_file(static_cast<size_t>(current_))) {
    try {
      return editor_->grid(static_cast<size_t>(current_));
    } catch (const std::exception& e) {
      status_->setText(QString::fromStdString(e.what()));
      return std::nullopt;
    }
  }
  const auto file = grid_file(source);
  if (!file || !fs::exists(*file)) return std::nullopt;
  try {
    const OccupancyFormat format = source == VoxelSource::Labels ? labels_format_ : *guess_format(*file);
    return read_occupancy(*file, format, grid_spec_, sequence_->ontology());
  } catch (const std::exception& e) {
    status_->setText(QString::fromStdString(e.what()));
    return std::nullopt;
  }
}

void MainWindow::load_grid() {
  grid_loaded_ = false;
  grid_rows_.clear();
  confidence_.clear();
  nearest_.clear();
  const Palette classes = occupancy_palette(sequence_->ontology());
  if (source_ == VoxelSource::Difference) {
    auto truth = read_grid(VoxelSource::Truth), labels = read_grid(VoxelSource::Labels);
    if (truth && labels) {
      DiffCounts counts;
      grid_ = diff_grids(*truth, *labels, &counts);
      grid_loaded_ = true;
      status_->setText(tr("labels against truth: %1 same, %2 missing, %3 extra, %4 other class")
                           .arg(counts.count[kDiffSame]).arg(counts.count[kDiffMissing])
                           .arg(counts.count[kDiffExtra]).arg(counts.count[kDiffOtherClass]));
    }
  } else if (source_ == VoxelSource::Prediction || source_ == VoxelSource::PredictionDiff) {
    const auto it = predictions_.find(static_cast<size_t>(current_));
    if (it != predictions_.end()) {
      if (source_ == VoxelSource::Prediction) {
        grid_ = it->second;
        grid_loaded_ = true;
      } else if (auto reference = reference_grid()) {
        DiffCounts counts;
        OccupancyGrid truth = *reference, prediction = it->second;
        if (highlight_ != 0)  // a table click: only voxels where either side is that class
          for (size_t v = 0; v < truth.size(); ++v)
            if (truth.labels()[v] != highlight_ && prediction.labels()[v] != highlight_) truth.labels()[v] = prediction.labels()[v] = kEmpty;
        grid_ = diff_grids(truth, prediction, &counts);
        grid_loaded_ = true;
        status_->setText(tr("prediction against ground truth: %1 true positive, %2 false negative, %3 false positive, %4 wrong class")
                             .arg(counts.count[kDiffSame]).arg(counts.count[kDiffMissing])
                             .arg(counts.count[kDiffExtra]).arg(counts.count[kDiffOtherClass]));
      }
    } else {
      status_->setText(tr("no OFFOcc prediction for this scan: Pipeline › Run OFFOcc (Ctrl+Shift+P)"));
    }
  } else if (source_ == VoxelSource::Edits) {
    const auto scan = static_cast<size_t>(current_);
    if (editor_->is_open() && editor_->has_file(scan)) {
      try {
        DiffCounts counts;
        grid_ = diff_grids(editor_->automatic_grid(scan), editor_->grid(scan), &counts);
        grid_loaded_ = true;
        status_->setText(tr("edits against the automatic grid: %1 same, %2 removed, %3 added, %4 relabelled")
                             .arg(counts.count[kDiffSame]).arg(counts.count[kDiffMissing])
                             .arg(counts.count[kDiffExtra]).arg(counts.count[kDiffOtherClass]));
      } catch (const std::exception& e) {
        status_->setText(QString::fromStdString(e.what()));
      }
    }
  } else if (auto grid = read_grid(source_)) {
    grid_ = std::move(*grid);
    grid_loaded_ = true;
    // The vote side file's rows follow the pipeline's grid, not the edited one.
    const bool edited = source_ == VoxelSource::Labels && editor_->is_open();
    const OccupancyGrid rows_of = edited ? editor_->automatic_grid(static_cast<size_t>(current_)) : OccupancyGrid();
    const OccupancyGrid& rows_grid = edited ? rows_of : grid_;
    for (size_t v = 0; v < rows_grid.size(); ++v)
      if (rows_grid.labels()[v] != kEmpty) grid_rows_.push_back(static_cast<uint32_t>(v));
    const fs::path file = *grid_file(source_);
    const fs::path side = file.parent_path() / (file.stem().string() + "_vote.npz");
    if (source_ == VoxelSource::Labels && fs::exists(side)) {
      try {
        const auto arrays = read_npz(side);
        const auto& c = arrays.at("confidence");
        const auto& d = arrays.at("nearest_distance");
        confidence_.assign(c.as<float>(), c.as<float>() + c.element_count());
        nearest_.assign(d.as<float>(), d.as<float>() + d.element_count());
      } catch (const std::exception& e) {
        status_->setText(QString::fromStdString(e.what()));
      }
    }
  }
  const bool difference =
      source_ == VoxelSource::Difference || source_ == VoxelSource::Edits || source_ == VoxelSource::PredictionDiff;
  rebuild_review_queue();
  // The legend filters classes; the difference layer's labels are kinds.
  VoxelFilter filter = legend_filter();
  if (difference) filter.visible = VoxelFilter{}.visible;
  scene_view_->set_voxel_filter(filter, false);
  scene_view_->show_voxels(grid_loaded_ ? &grid_ : nullptr, grid_spec_, difference ? difference_palette() : classes);
  if (compare_) {
    std::optional<OccupancyGrid> other;
    if (compare_dir_) {
      const fs::path file = *compare_dir_ / (layout::frame_name(sequence_->frame(static_cast<size_t>(current_))) + ".npy");
      if (fs::exists(file)) {
        try {
          other = read_occupancy(file, compare_format_, grid_spec_, sequence_->ontology());
        } catch (const std::exception& e) {
          status_->setText(QString::fromStdString(e.what()));
        }
      }
    } else {
      other = read_grid(VoxelSource::Truth);
    }
    if (source_ == VoxelSource::None) other.reset();  // both views follow the voxel layer's on/off
    if (other) compare_grid_ = std::move(*other);
    compare_view_->set_voxel_filter(legend_filter(), false);
    compare_view_->show_voxels(other ? &compare_grid_ : nullptr, grid_spec_, classes);
  }
  update_legend();
}

void MainWindow::set_compare(bool on) {
  compare_ = on;
  compare_action_->setChecked(on);
  compare_view_->setVisible(on);
  if (on && sequence_ && current_ >= 0) {
    compare_view_->show_scan(sequence_->load_scan(static_cast<size_t>(current_)), grid_spec_, sequence_->ontology(), static_cast<uint32_t>(current_));
    compare_view_->set_guides(guides_for(static_cast<size_t>(current_)));
    update_world_layers();
    load_grid();
  }
}

void MainWindow::update_legend() {
  std::array<size_t, 256> counts{};
  // a difference holds kinds, not classes
  const bool classes = grid_loaded_ && source_ != VoxelSource::Difference && source_ != VoxelSource::Edits &&
                       source_ != VoxelSource::PredictionDiff;
  if (classes)
    for (uint8_t l : grid_.labels()) ++counts[l];
  const QSignalBlocker block(legend_);
  for (int r = 0; r < legend_->topLevelItemCount(); ++r) {
    QTreeWidgetItem* item = legend_->topLevelItem(r);
    item->setText(1, classes ? QString::number(counts[static_cast<size_t>(item->data(0, Qt::UserRole).toInt())]) : "–");
  }
}

VoxelFilter MainWindow::legend_filter() const {
  VoxelFilter filter;
  if (z_slice_ >= 0) filter.k_max = z_slice_;
  if (clip_box_) {
    filter.box_min = clip_box_->first;
    filter.box_max = clip_box_->second;
  }
  for (int r = 0; r < legend_->topLevelItemCount(); ++r) {
    QTreeWidgetItem* item = legend_->topLevelItem(r);
    filter.visible[static_cast<size_t>(item->data(0, Qt::UserRole).toInt())] = item->checkState(0) == Qt::Checked;
  }
  return filter;
}

void MainWindow::apply_legend_filter() {
  if (source_ != VoxelSource::Difference && source_ != VoxelSource::Edits && source_ != VoxelSource::PredictionDiff) {
    scene_view_->set_voxel_filter(legend_filter());
  } else {
    VoxelFilter kinds = legend_filter();
    kinds.visible = VoxelFilter{}.visible;
    scene_view_->set_voxel_filter(kinds);
  }
  if (compare_) compare_view_->set_voxel_filter(legend_filter());
}

void MainWindow::update_overlay(const Scan& scan) {
  std::vector<QPointF> points;
  std::vector<QColor> colors;
  // Without the camera's calibration there is nothing to project with (show_scan says why).
  if (overlay_ && sequence_->calibration().camera_ready()) {
    for (const ImagePoint& p : project_scan(scan, sequence_->calibration())) {
      points.emplace_back(p.u, p.v);
      const RawClass* cls = scan.labelled ? sequence_->ontology().find_raw(scan.labels[p.source]) : nullptr;
      colors.push_back(cls ? to_qcolor(cls->color) : QColor(255, 255, 255));
    }
  }
  image_view_->set_overlay(std::move(points), std::move(colors));
}

void MainWindow::show_scan(int index) {
  if (!sequence_ || index < 0 || index >= static_cast<int>(sequence_->size())) return;
  if (editor_->stroking()) editor_->end_stroke(tr("Brush"));
  current_ = index;
  scan_list_->setCurrentRow(index);
  timeline_->setValue(index);
  const auto i = static_cast<size_t>(index);
  const auto image = sequence_->image_path(i);
  image_view_->show_image(image ? QString::fromStdString(image->string()) : QString());
  try {
    const Scan scan = sequence_->load_scan(i);
    scene_view_->show_scan(scan, grid_spec_, sequence_->ontology(), static_cast<uint32_t>(i));
    scene_view_->set_guides(guides_for(i));
    if (compare_) {
      compare_view_->show_scan(scan, grid_spec_, sequence_->ontology(), static_cast<uint32_t>(i));
      compare_view_->set_guides(guides_for(i));
    }
    update_world_layers();
    update_overlay(scan);
    QString camera;
    if (!sequence_->calibration().camera_ready())
      camera = tr(" · camera overlay and frustum off: %1 (wildocc info lists where it was looked for)")
                   .arg(QString::fromStdString(sequence_->calibration().camera_missing()));
    status_->setText(tr("scan %1 of %2 · %3 points of %4 records%5")
                         .arg(index + 1)
                         .arg(sequence_->size())
                         .arg(scan.points.size())
                         .arg(scan.record_count)
                         .arg(camera));
  } catch (const std::exception& e) {
    status_->setText(QString::fromStdString(e.what()));
  }
  load_grid();
  update_iou_table();
  const bool editable = source_ == VoxelSource::Labels && editor_->is_open() && editor_->has_file(i);
  edit_tools_->set_context(editable ? std::optional<size_t>(i) : std::nullopt, grid_spec_,
                           [this] { return scene_view_->voxel_filter(); }, [this] { return lock_rules(); });
}

void MainWindow::set_window_layer(int layer, bool on) {
  world_actions_.at(static_cast<size_t>(layer))->setChecked(on);
  update_world_layers();
}

void MainWindow::update_world_layers() {
  if (!sequence_ || current_ < 0) return;
  update_world_layers_of(*scene_view_, labels_dir_, world_folder_);
  if (compare_ && compare_dir_) update_world_layers_of(*compare_view_, compare_dir_, compare_world_folder_);
}

// `loaded`: the intermediate folder whose files the view holds now.
void MainWindow::update_world_layers_of(SceneView& view, const std::optional<fs::path>& labels,
                                        std::optional<fs::path>& loaded) {
  using W = SceneLayers::WorldLayer;
  const W kinds[4] = {W::Aggregate, W::GroundMesh, W::NonGroundMesh, W::SceneMesh};
  const char* files[4] = {"aggregated.ply", "ground_mesh.ply", "non_ground_mesh.ply", "scene_mesh.ply"};
  bool any = false;
  for (QAction* a : world_actions_) any |= a->isChecked();
  SceneLayers& layers = view.layers();
  if (any && labels) {
    const auto folder = intermediate_folder(*labels, *sequence_, static_cast<size_t>(current_));
    if (folder != loaded) {
      layers.clear_world_layers();
      loaded = folder;
      if (folder) {
        try {
          if (fs::exists(*folder / files[0])) layers.set_world_cloud(read_point_cloud(*folder / files[0]));
          for (int l = 1; l < 4; ++l)
            if (fs::exists(*folder / files[l])) layers.set_world_mesh(kinds[l], read_mesh(*folder / files[l]));
        } catch (const std::exception& e) {
          status_->setText(QString::fromStdString(e.what()));
        }
      } else {
        status_->setText(tr("no intermediate outputs for this scan's window: Pipeline › Generate (Ctrl+G), or wildocc generate --save-intermediate"));
      }
    }
  }
  const Eigen::Isometry3d world_from_ego = sequence_->poses()[static_cast<size_t>(current_)] * grid_spec_.sensor_to_ego.inverse();
  layers.set_ego_from_world(world_from_ego.inverse());
  for (int l = 0; l < 4; ++l) layers.set_world_visible(kinds[l], world_actions_[static_cast<size_t>(l)]->isChecked());
  view.render_frame();
}

std::vector<std::vector<Eigen::Vector3f>> MainWindow::guides_for(size_t scan) const {
  // Everything in the scan's ego frame: the trajectory through every pose,
  // and the camera frustum out to 4 m.
  const Eigen::Isometry3d ego_from_world = (sequence_->poses()[scan] * grid_spec_.sensor_to_ego.inverse()).inverse();
  std::vector<std::vector<Eigen::Vector3f>> lines(1);
  for (const auto& pose : sequence_->poses()) lines[0].push_back((ego_from_world * pose.translation()).cast<float>());
  for (const auto& edge : camera_frustum(sequence_->calibration(), 4.0)) {
    if (!sequence_->calibration().camera_ready()) break;  // no frustum drawn from a default mount
    lines.emplace_back();
    for (const auto& p : edge) lines.back().push_back((grid_spec_.sensor_to_ego * p).cast<float>());
  }
  const auto add_box = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    const auto corner = [&](int c) {
      return Eigen::Vector3f((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    };
    for (int c = 0; c < 8; ++c)
      for (int bit : {1, 2, 4})
        if (!(c & bit)) lines.push_back({corner(c), corner(c | bit)});
  };
  add_box(grid_spec_.min, grid_spec_.max());
  if (clip_box_) {
    const auto& [lo, hi] = *clip_box_;
    const double s = grid_spec_.voxel_size;
    add_box(grid_spec_.min + s * Eigen::Vector3d(lo[0], lo[1], lo[2]), grid_spec_.min + s * Eigen::Vector3d(hi[0] + 1, hi[1] + 1, hi[2] + 1));
  }
  return lines;
}

void MainWindow::pick_voxel(const VoxelIndex& v) {
  if (!grid_loaded_ || !grid_.contains(v[0], v[1], v[2])) return;
  const uint8_t label = grid_.at(v[0], v[1], v[2]);
  const OccupancyClass* cls = sequence_->ontology().find_occupancy(label);
  const Eigen::Vector3d c = grid_spec_.center(v[0], v[1], v[2]);
  QString text = tr("voxel (%1, %2, %3)\ncentre (%4, %5, %6) m, ego frame\nclass %7 (%8)")
                     .arg(v[0]).arg(v[1]).arg(v[2])
                     .arg(c.x(), 0, 'f', 2).arg(c.y(), 0, 'f', 2).arg(c.z(), 0, 'f', 2)
                     .arg(cls ? QString::fromStdString(cls->name) : "?").arg(label);
  const auto linear = static_cast<uint32_t>(grid_spec_.linear_index(v[0], v[1], v[2]));
  const auto row = std::lower_bound(grid_rows_.begin(), grid_rows_.end(), linear);
  if (row != grid_rows_.end() && *row == linear) {
    const auto r = static_cast<size_t>(row - grid_rows_.begin());
    if (r < confidence_.size())
      text += tr("\nvote confidence %1\nnearest point %2 m").arg(confidence_[r], 0, 'f', 2).arg(nearest_[r], 0, 'f', 3);
  }
  properties_->setText(text);
}

QString MainWindow::properties_text() const { return properties_->text(); }

void MainWindow::step(int delta) {
  if (sequence_) show_scan(std::clamp(current_ + delta, 0, static_cast<int>(sequence_->size()) - 1));
}

void MainWindow::toggle_play() {
  if (play_timer_->isActive()) play_timer_->stop();
  else if (sequence_) play_timer_->start();
}

void MainWindow::update_title() {
  // [*]: Qt shows the dirty marker there while there are unsaved edits.
  setWindowTitle(sequence_ ? tr("%1[*] — WildOcc Studio").arg(QString::fromStdString(sequence_->root().string()))
                           : tr("WildOcc Studio[*]"));
}

QStringList MainWindow::recent_sequences() const { return QSettings().value("recent_sequences").toStringList(); }

void MainWindow::update_recent_menu() {
  recent_menu_->clear();
  const QStringList recent = recent_sequences();
  for (int r = 0; r < recent.size(); ++r) {
    QAction* a = recent_menu_->addAction(QString("&%1 %2").arg(r + 1).arg(recent[r]), this, [this, folder = recent[r]] { open_sequence(folder); });
    a->setShortcut(QKeySequence(Qt::CTRL | Qt::ALT | static_cast<Qt::Key>(Qt::Key_1 + r)));
  }
  recent_menu_->setEnabled(!recent.isEmpty());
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
  QSettings settings;
  settings.setValue("window/geometry", saveGeometry());
  settings.setValue("window/state", saveState());
  QMainWindow::closeEvent(event);
}

QString MainWindow::cache_folder() const {
  if (!sequence_) return {};
  // One folder per sequence path, in the user's cache.
  const QString root = QString::fromStdString(fs::absolute(sequence_->root()).lexically_normal().string());
  const QString key = QCryptographicHash::hash(root.toUtf8(), QCryptographicHash::Sha1).toHex().left(12);
  return QStandardPaths::writableLocation(QStandardPaths::CacheLocation) + "/generated/" +
         QString::fromStdString(sequence_->root().filename().string()) + "-" + key;
}

void MainWindow::generate_current_window(const QString& out) {
  if (!sequence_ || current_ < 0 || job_->running()) return;
  // The result replaces the open labels: unsaved edits are settled first
  // (save, discard or cancel), never dropped.
  if (!settle_unsaved_edits()) return;
  const QString folder = out.isEmpty() ? cache_folder() : out;
  GtConfig config;
  const QString config_file = QSettings().value("pipeline/config").toString();
  try {
    if (!config_file.isEmpty()) config = GtConfig::from_yaml_file(config_file.toStdString());
  } catch (const std::exception& e) {
    status_->setText(QString::fromStdString(e.what()));
    return;
  }
  config.grid = grid_spec_;
  config.save_intermediate = true;  // the window layers come from these
  const fs::path root = sequence_->root();
  const size_t scan = static_cast<size_t>(current_);
  // The job opens its own Sequence: the window may open another meanwhile.
  job_->start(tr("Generating ground truth"), [root, scan, config, target = folder.toStdString()](Progress& progress) {
    const Sequence seq = Sequence::open(root);
    generate_ground_truth(seq, target, config, progress, scan);
  });
  auto connection = std::make_shared<QMetaObject::Connection>();
  *connection = connect(job_, &BackgroundJob::finished, this, [this, folder, connection](bool ok, bool cancelled, const QString& error) {
    disconnect(*connection);
    if (ok && editor_->dirty()) {
      // Edited while the job ran: keep the edits, leave the result for later.
      status_->setText(tr("ground truth of this window is in %1; not opened, to keep your unsaved edits (save, then open it)")
                           .arg(folder));
    } else if (ok) {
      open_labels(folder, false);
      world_folder_.reset();
      update_world_layers();
      status_->setText(tr("ground truth of this window in %1").arg(folder));
    } else {
      status_->setText(cancelled ? tr("generation cancelled; finished scans are kept and reused") : error);
      if (!cancelled && isVisible()) QMessageBox::critical(this, tr("Generation failed"), error);
    }
  });
}

// ---- label editing --------------------------------------------------------

bool MainWindow::edit_box(bool clear) {
  if (!sequence_ || current_ < 0 || source_ != VoxelSource::Labels || !editor_->is_open() ||
      !editor_->has_file(static_cast<size_t>(current_))) {
    status_->setText(tr("box edits work on the generated labels layer (L) of an opened labels folder"));
    return false;
  }
  VoxelIndex lo, hi;
  for (size_t a = 0; a < 3; ++a) {
    lo[a] = clip_spins_[2 * a]->value();
    hi[a] = clip_spins_[2 * a + 1]->value();
  }
  const auto scan = static_cast<size_t>(current_);
  const uint8_t label = clear ? kEmpty : edit_tools_->label();
  return editor_->apply({{scan, make_label_edit(editor_->grid(scan), select_box(grid_spec_, lo, hi), label, edit_tools_->rules(), true)}},
                        clear ? tr("Clear box") : tr("Relabel box"));
}

void MainWindow::build_edit_actions(QMenu* edit) {
  QAction* undo = editor_->undo_stack()->createUndoAction(this, tr("&Undo"));
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = editor_->undo_stack()->createRedoAction(this, tr("&Redo"));
  redo->setShortcuts({QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), QKeySequence(Qt::CTRL | Qt::Key_Y)});
  QAction* save = new QAction(tr("&Save labels"), this);
  save->setShortcut(QKeySequence::Save);
  connect(save, &QAction::triggered, this, [this] { save_labels(); });
  edit->addActions({undo, redo, save});
  edit->addSeparator();
  QMenu* tools = edit->addMenu(tr("&Tools"));
  for (QAction* a : edit_tools_->tool_actions()) tools->addAction(a);
  QMenu* classes = edit->addMenu(tr("&Class"));
  int n = 0;
  for (const auto& cls : Ontology::default_ontology().occupancy_classes()) {
    if (cls.id == kEmpty || cls.id == kIgnore || n >= 9) continue;
    QAction* a = classes->addAction(QString("%1 %2").arg(n + 1).arg(QString::fromStdString(cls.name)), this,
                                    [this, id = cls.id] { edit_tools_->set_label(id); });
    a->setShortcut(QKeySequence(static_cast<Qt::Key>(Qt::Key_1 + n++)));
    addAction(a);
  }
  edit->addSeparator();
  QAction* propagate = edit->addAction(tr("Apply last edit to the &window…"), this, [this] { apply_last_edit_to_window(true); });
  propagate->setShortcut(QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_W));
  QAction* next = edit->addAction(tr("Next uncertain voxel"), this, [this] { review_step(+1); });
  next->setShortcut(Qt::Key_BracketRight);
  QAction* previous = edit->addAction(tr("Previous uncertain voxel"), this, [this] { review_step(-1); });
  previous->setShortcut(Qt::Key_BracketLeft);
  for (QAction* a : {undo, redo, save, propagate, next, previous}) addAction(a);
  for (QAction* a : edit_tools_->tool_actions()) addAction(a);
}

void MainWindow::build_edit_docks() {
  auto* tools_dock = new QDockWidget(tr("Edit"), this);
  tools_dock->setObjectName("edit");
  tools_dock->setWidget(edit_tools_);
  addDockWidget(Qt::LeftDockWidgetArea, tools_dock);

  auto* history = new QUndoView(editor_->undo_stack(), this);
  history->setEmptyLabel(tr("<opened>"));
  history->setFocusPolicy(Qt::NoFocus);
  auto* history_dock = new QDockWidget(tr("Undo history"), this);
  history_dock->setObjectName("history");
  history_dock->setWidget(history);
  addDockWidget(Qt::RightDockWidgetArea, history_dock);

  auto* review = new QWidget(this);
  auto* layout = new QVBoxLayout(review);
  auto* threshold_label = new QLabel(review);
  auto* threshold = new QSlider(Qt::Horizontal, review);
  threshold->setRange(5, 100);
  threshold->setValue(static_cast<int>(review_threshold_ * 100));
  threshold->setFocusPolicy(Qt::NoFocus);
  threshold_label->setText(tr("vote confidence below %1").arg(review_threshold_, 0, 'f', 2));
  connect(threshold, &QSlider::valueChanged, this, [this, threshold_label](int v) {
    threshold_label->setText(tr("vote confidence below %1").arg(v / 100.0, 0, 'f', 2));
    set_review_threshold(v / 100.0);
  });
  review_list_ = new QListWidget(review);
  review_list_->setFocusPolicy(Qt::NoFocus);
  connect(review_list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0 && row != review_position_) review_step(row - review_position_);
  });
  review_label_ = new QLabel(review);
  auto* buttons = new QWidget(review);
  auto* h = new QHBoxLayout(buttons);
  h->setContentsMargins(0, 0, 0, 0);
  auto* previous = new QPushButton(tr("[ previous"), buttons);
  auto* next = new QPushButton(tr("next ]"), buttons);
  previous->setFocusPolicy(Qt::NoFocus);
  next->setFocusPolicy(Qt::NoFocus);
  connect(previous, &QPushButton::clicked, this, [this] { review_step(-1); });
  connect(next, &QPushButton::clicked, this, [this] { review_step(+1); });
  h->addWidget(previous);
  h->addWidget(next);
  layout->addWidget(threshold_label);
  layout->addWidget(threshold);
  layout->addWidget(review_list_, 1);
  layout->addWidget(review_label_);
  layout->addWidget(buttons);
  auto* review_dock = new QDockWidget(tr("Review queue"), this);
  review_dock->setObjectName("review");
  review_dock->setWidget(review);
  addDockWidget(Qt::RightDockWidgetArea, review_dock);
  tabifyDockWidget(history_dock, review_dock);
}

EditRules MainWindow::lock_rules() const {
  EditRules rules;
  for (int r = 0; r < legend_->topLevelItemCount(); ++r) {
    QTreeWidgetItem* item = legend_->topLevelItem(r);
    rules.locked[static_cast<size_t>(item->data(0, Qt::UserRole).toInt())] = item->checkState(2) == Qt::Checked;
  }
  return rules;
}

void MainWindow::on_edited(size_t scan) {
  if (static_cast<int>(scan) != current_) return;
  if (source_ == VoxelSource::Labels) {
    grid_ = editor_->grid(scan);  // a copy: the view keeps a pointer to grid_
    grid_loaded_ = true;
    scene_view_->show_voxels(&grid_, grid_spec_, occupancy_palette(sequence_->ontology()));
    update_legend();
  } else if (source_ == VoxelSource::Edits || source_ == VoxelSource::PredictionDiff) {  // the diff's reference changed
    load_grid();
  }
}

bool MainWindow::save_labels(QString* error) {
  try {
    const size_t scans = editor_->dirty_scans().size();
    editor_->save();
    status_->setText(tr("saved %1 edited scans to %2").arg(scans).arg(labels_dir_ ? QString::fromStdString(labels_dir_->string()) : QString()));
    return true;
  } catch (const std::exception& e) {
    const QString message = QString::fromStdString(e.what());
    if (error) *error = message;
    if (isVisible()) QMessageBox::critical(this, tr("Cannot save labels"), message + tr("\nYour edits are still here and in the journal."));
    return false;
  }
}

bool MainWindow::settle_unsaved_edits() {
  if (!editor_->dirty()) return true;
  const auto answer = QMessageBox::question(this, tr("Unsaved edits"),
                                            tr("%1 scans have unsaved label edits. Save them?").arg(editor_->dirty_scans().size()),
                                            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Save) return save_labels();
  editor_->discard_recovery();
  editor_->close();
  return true;
}

void MainWindow::offer_recovery() {
  const auto pending = editor_->pending_recovery();
  if (pending.empty()) return;
  const auto answer = QMessageBox::question(
      this, tr("Restore unsaved edits?"),
      tr("The studio stopped before saving edits of %1 scans in this folder. Restore them?").arg(pending.size()),
      QMessageBox::Yes | QMessageBox::Discard, QMessageBox::Yes);
  if (answer == QMessageBox::Yes) {
    QStringList skipped;
    const size_t voxels = editor_->restore(&skipped);
    status_->setText(tr("restored %1 edited voxels").arg(voxels));
    if (!skipped.isEmpty()) QMessageBox::warning(this, tr("Some edits were not restored"), skipped.join("\n"));
  } else {
    editor_->discard_recovery();
  }
}

size_t MainWindow::apply_last_edit_to_window(bool confirm) {
  if (!sequence_ || current_ < 0 || !editor_->is_open() || !labels_dir_) return 0;
  const auto scan = static_cast<size_t>(current_);
  const auto [first, last] = window_of_scan(*labels_dir_, *sequence_, scan);
  LabelEditor::Preview preview = editor_->preview_propagation(scan, first, last, edit_tools_->rules());
  if (preview.edits.empty()) {
    status_->setText(tr("the last edit of this scan changes nothing in the other scans of its window"));
    return 0;
  }
  if (confirm && QMessageBox::question(this, tr("Apply to window"),
                                       tr("The last edit changes %1 voxels in %2 other scans of scans %3–%4. Apply?")
                                           .arg(preview.voxels).arg(preview.edits.size()).arg(first).arg(last - 1)) != QMessageBox::Yes)
    return 0;
  const size_t voxels = preview.voxels, scans = preview.edits.size();
  editor_->apply(std::move(preview.edits), tr("Apply to window: %1 voxels in %2 scans").arg(voxels).arg(scans));
  status_->setText(tr("applied to the window: %1 voxels in %2 scans (one undo step)").arg(voxels).arg(scans));
  return voxels;
}

void MainWindow::rebuild_review_queue() {
  if (!review_list_) return;
  review_ = source_ == VoxelSource::Labels ? low_confidence_voxels(grid_rows_, confidence_, static_cast<float>(review_threshold_))
                                           : std::vector<ReviewItem>{};
  review_position_ = -1;
  const QSignalBlocker block(review_list_);
  review_list_->clear();
  for (const ReviewItem& item : review_) {
    const VoxelIndex v = grid_spec_.unravel(item.voxel);
    review_list_->addItem(tr("(%1, %2, %3)  confidence %4").arg(v[0]).arg(v[1]).arg(v[2]).arg(item.confidence, 0, 'f', 2));
  }
  update_review_label();
}

void MainWindow::set_review_threshold(double threshold) {
  review_threshold_ = threshold;
  rebuild_review_queue();
}

size_t MainWindow::reviewed_count() const {
  const auto it = reviewed_.find(static_cast<size_t>(std::max(current_, 0)));
  if (it == reviewed_.end()) return 0;
  return static_cast<size_t>(std::count_if(review_.begin(), review_.end(), [&](const ReviewItem& r) { return it->second.count(r.voxel) > 0; }));
}

void MainWindow::update_review_label() {
  const size_t done = reviewed_count();
  review_label_->setText(review_.empty() ? tr("no voxels to review (generated labels with a _vote.npz)")
                                         : tr("reviewed %1 · remaining %2").arg(done).arg(review_.size() - done));
}

std::optional<VoxelIndex> MainWindow::review_current() const {
  if (review_position_ < 0 || review_position_ >= static_cast<int>(review_.size())) return std::nullopt;
  return grid_spec_.unravel(review_[static_cast<size_t>(review_position_)].voxel);
}

void MainWindow::review_step(int delta) {
  if (review_.empty()) return;
  review_position_ = std::clamp(review_position_ + delta, 0, static_cast<int>(review_.size()) - 1);
  const ReviewItem& item = review_[static_cast<size_t>(review_position_)];
  reviewed_[static_cast<size_t>(current_)].insert(item.voxel);
  {
    const QSignalBlocker block(review_list_);
    review_list_->setCurrentRow(review_position_);
  }
  const VoxelIndex v = grid_spec_.unravel(item.voxel);
  scene_view_->fly_to(grid_spec_.center(v[0], v[1], v[2]));
  pick_voxel(v);
  update_review_label();
}

// ---- OFFOcc ---------------------------------------------------------------

void MainWindow::build_iou_dock() {
  iou_table_ = new QTableWidget(this);
  iou_table_->setColumnCount(2);
  iou_table_->setHorizontalHeaderLabels({tr("IoU this scan"), tr("IoU all run")});
  QStringList rows{tr("geometry")};
  for (const auto& cls : Ontology::default_ontology().occupancy_classes())
    if (cls.id != kEmpty && cls.id != kIgnore) rows << QString::fromStdString(cls.name);
  iou_table_->setRowCount(static_cast<int>(rows.size()));
  iou_table_->setVerticalHeaderLabels(rows);
  iou_table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  iou_table_->setFocusPolicy(Qt::NoFocus);
  iou_table_->setToolTip(tr("Click a class to show only its voxels in the prediction-against-truth layer"));
  connect(iou_table_, &QTableWidget::cellClicked, this, [this](int row, int) {
    highlight_class(static_cast<uint8_t>(row == 0 || highlight_ == row ? 0 : row));  // rows follow class ids 1–8
  });
  auto* dock = new QDockWidget(tr("OFFOcc IoU"), this);
  dock->setObjectName("offocc");
  dock->setWidget(iou_table_);
  addDockWidget(Qt::RightDockWidgetArea, dock);
  for (QDockWidget* other : findChildren<QDockWidget*>())
    if (other->objectName() == "review") tabifyDockWidget(other, dock);
  update_iou_table();
}

std::optional<OccupancyGrid> MainWindow::reference_grid() {
  if (editor_->is_open() && current_ >= 0 && editor_->has_file(static_cast<size_t>(current_)))
    return editor_->grid(static_cast<size_t>(current_));
  return read_grid(VoxelSource::Truth);
}

void MainWindow::set_offocc_checkpoint(const QString& folder) { QSettings().setValue("offocc/checkpoint", folder); }

void MainWindow::set_prediction(size_t scan, OccupancyGrid prediction) {
  const int shown = current_;
  current_ = static_cast<int>(scan);
  if (auto reference = reference_grid()) {
    auto cm = std::make_unique<ConfusionMatrix>();
    cm->add(*reference, prediction);
    confusions_[scan] = std::move(cm);
  }
  current_ = shown;
  predictions_[scan] = std::move(prediction);
  update_iou_table();
  if (static_cast<int>(scan) == current_) set_voxel_source(VoxelSource::PredictionDiff);
}

bool MainWindow::run_offocc() {
#ifdef WILDOCC_HAVE_TORCH
  const QString checkpoint = QSettings().value("offocc/checkpoint").toString();
  if (!sequence_ || current_ < 0 || checkpoint.isEmpty() || job_->running()) {
    status_->setText(checkpoint.isEmpty() ? tr("choose an OFFOcc checkpoint first: Pipeline › Choose OFFOcc checkpoint")
                                          : tr("open a sequence first"));
    return false;
  }
  const auto scan = static_cast<size_t>(current_);
  auto result = std::make_shared<OccupancyGrid>();
  job_->start(tr("Running OFFOcc"), [result, ckpt = checkpoint.toStdString(), root = sequence_->root(), scan](Progress& progress) {
    progress.begin("OFFOcc forward", 1);
    *result = predict_scan(ckpt, root, scan);
    progress.end();
  });
  auto connection = std::make_shared<QMetaObject::Connection>();
  *connection = connect(job_, &BackgroundJob::finished, this, [this, result, scan, connection](bool ok, bool cancelled, const QString& error) {
    disconnect(*connection);
    if (ok) set_prediction(scan, std::move(*result));
    else status_->setText(cancelled ? tr("OFFOcc run cancelled") : error);
    if (!ok && !cancelled && isVisible()) QMessageBox::critical(this, tr("OFFOcc failed"), error);
  });
  return true;
#else
  status_->setText(tr("this studio was built without LibTorch: install libtorch-dev and rebuild"));
  return false;
#endif
}

double MainWindow::prediction_iou(uint8_t cls, bool all_scans) const {
  ConfusionMatrix sum;
  for (const auto& [scan, cm] : confusions_) {
    if (!all_scans && static_cast<int>(scan) != current_) continue;
    for (int t = 0; t < 256; ++t)
      for (int p = 0; p < 256; ++p)
        if (const uint64_t n = cm->at(static_cast<uint8_t>(t), static_cast<uint8_t>(p))) sum.add(static_cast<uint8_t>(t), static_cast<uint8_t>(p), n);
  }
  if (sum.total() == 0) return std::nan("");
  return 100 * (cls == 0 ? sum.geometry_iou() : sum.class_iou(cls));
}

void MainWindow::update_iou_table() {
  if (!iou_table_) return;
  for (int row = 0; row < iou_table_->rowCount(); ++row)
    for (int column = 0; column < 2; ++column) {
      const double iou = prediction_iou(static_cast<uint8_t>(row), column == 1);
      auto* item = new QTableWidgetItem(std::isnan(iou) ? QString("–") : QString::number(iou, 'f', 1));
      if (row == highlight_ && row != 0) item->setBackground(QColor(255, 230, 120));
      iou_table_->setItem(row, column, item);
    }
}

void MainWindow::highlight_class(uint8_t cls) {
  highlight_ = cls;
  update_iou_table();
  if (source_ == VoxelSource::PredictionDiff) load_grid();
  else set_voxel_source(VoxelSource::PredictionDiff);
}

}  // namespace wildocc
