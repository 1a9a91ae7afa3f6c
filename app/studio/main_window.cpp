#include "app/studio/main_window.h"

#include <QAction>
#include <QActionGroup>
#include <QDockWidget>
#include <QFileDialog>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QSettings>
#include <QSlider>
#include <QStatusBar>
#include <QTimer>
#include <QVBoxLayout>

#include "core/common/error.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "widgets/views/cloud_view.h"
#include "widgets/views/image_view.h"

namespace wildocc {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  cloud_view_ = new CloudView(this);
  setCentralWidget(cloud_view_);
  status_ = new QLabel(this);
  statusBar()->addWidget(status_, 1);
  play_timer_ = new QTimer(this);
  play_timer_->setInterval(100);  // 10 Hz, the LiDAR's rate
  connect(play_timer_, &QTimer::timeout, this, [this] {
    if (sequence_ && current_ + 1 < static_cast<int>(sequence_->size())) step(+1);
    else toggle_play();
  });
  build_docks();
  build_actions();
  update_title();
  resize(1280, 800);
}

MainWindow::~MainWindow() = default;

void MainWindow::build_actions() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  QAction* open = file->addAction(tr("&Open sequence…"), this, &MainWindow::choose_sequence);
  open->setShortcut(QKeySequence::Open);
  file->addSeparator();
  QAction* quit = file->addAction(tr("&Quit"), this, &QWidget::close);
  quit->setShortcut(QKeySequence::Quit);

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

  QMenu* view = menuBar()->addMenu(tr("&View"));
  auto* coloring = new QActionGroup(this);
  const std::pair<const char*, CloudColoring> modes[] = {
      {"Colour by &class", CloudColoring::Class}, {"Colour by &intensity", CloudColoring::Intensity},
      {"Colour by &height", CloudColoring::Height}};
  int n = 1;
  for (const auto& [label, mode] : modes) {
    QAction* a = view->addAction(tr(label), this, [this, mode = mode] { cloud_view_->set_coloring(mode); });
    a->setCheckable(true);
    a->setChecked(mode == CloudColoring::Class);
    a->setShortcut(QKeySequence(Qt::ALT | static_cast<Qt::Key>(Qt::Key_0 + n++)));
    coloring->addAction(a);
  }
  view->addSeparator();
  QAction* reset = view->addAction(tr("&Reset camera"), cloud_view_, &CloudView::reset_camera);
  reset->setShortcut(Qt::Key_R);
  for (QAction* a : {open, quit, next, previous, first, last, play_action_, reset}) addAction(a);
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

  image_view_ = new ImageView(this);
  auto* camera_dock = new QDockWidget(tr("Camera"), this);
  camera_dock->setObjectName("camera");
  camera_dock->setWidget(image_view_);
  addDockWidget(Qt::RightDockWidgetArea, camera_dock);
  resizeDocks({sequence_dock, camera_dock}, {200, 420}, Qt::Horizontal);
}

std::optional<QString> MainWindow::open_sequence(const QString& folder, bool interactive) {
  try {
    Sequence opened = Sequence::open(folder.toStdString());
    sequence_.emplace(std::move(opened));
  } catch (const std::exception& e) {
    const QString message = QString::fromStdString(e.what());
    if (interactive) QMessageBox::critical(this, tr("Cannot open sequence"), message);
    return message;
  }
  const std::filesystem::path grid_file = sequence_->root() / "wildocc_truth" / "grid.yaml";
  grid_ = std::filesystem::exists(grid_file) ? GridSpec::from_yaml_file(grid_file) : GridSpec::paper_default();
  QSettings().setValue("last_sequence", folder);
  current_ = -1;
  scan_list_->clear();
  for (size_t i = 0; i < sequence_->size(); ++i)
    scan_list_->addItem(QString::fromStdString(layout::frame_name(sequence_->frame(i))));
  timeline_->setRange(0, std::max(0, static_cast<int>(sequence_->size()) - 1));
  if (sequence_->size() > 0) show_scan(0);
  update_title();
  return std::nullopt;
}

void MainWindow::show_scan(int index) {
  if (!sequence_ || index < 0 || index >= static_cast<int>(sequence_->size())) return;
  current_ = index;
  scan_list_->setCurrentRow(index);
  timeline_->setValue(index);
  const auto i = static_cast<size_t>(index);
  try {
    const Scan scan = sequence_->load_scan(i);
    cloud_view_->show_scan(scan, grid_, sequence_->ontology());
    status_->setText(tr("scan %1 of %2 · %3 points of %4 records")
                         .arg(index + 1)
                         .arg(sequence_->size())
                         .arg(scan.points.size())
                         .arg(scan.record_count));
  } catch (const std::exception& e) {
    status_->setText(QString::fromStdString(e.what()));
  }
  const auto image = sequence_->image_path(i);
  image_view_->show_image(image ? QString::fromStdString(image->string()) : QString());
}

void MainWindow::choose_sequence() {
  const QString start = QSettings().value("last_sequence").toString();
  const QString folder = QFileDialog::getExistingDirectory(this, tr("Open RELLIS-3D sequence"), start);
  if (!folder.isEmpty()) open_sequence(folder);
}

void MainWindow::step(int delta) {
  if (sequence_) show_scan(std::clamp(current_ + delta, 0, static_cast<int>(sequence_->size()) - 1));
}

void MainWindow::toggle_play() {
  if (play_timer_->isActive()) play_timer_->stop();
  else if (sequence_) play_timer_->start();
}

void MainWindow::update_title() {
  setWindowTitle(sequence_ ? tr("%1 — WildOcc Studio").arg(QString::fromStdString(sequence_->root().string()))
                           : tr("WildOcc Studio"));
}

}  // namespace wildocc
