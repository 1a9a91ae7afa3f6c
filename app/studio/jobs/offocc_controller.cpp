#include "app/studio/jobs/offocc_controller.h"

#include <QSettings>
#include <QTableWidget>
#include <cmath>

#include "app/studio/session/studio_session.h"
#include "core/common/progress.h"
#include "core/formats/labels_folder.h"
#include "core/formats/occupancy_io.h"
#include "core/metrics/confusion.h"
#include "core/ontology/ontology.h"
#include "core/rellis/layout.h"
#include "widgets/jobs/background_job.h"
#include "core/offocc/offocc_plugin.h"

namespace wildocc {

OffoccController::OffoccController(StudioSession& session, BackgroundJob& job, QObject* parent)
    : QObject(parent), session_(session), job_(job) {}

OffoccController::~OffoccController() = default;

QTableWidget* OffoccController::build_table(QWidget* parent) {
  table_ = new QTableWidget(parent);
  table_->setColumnCount(2);
  table_->setHorizontalHeaderLabels({tr("IoU this scan"), tr("IoU all run")});
  QStringList rows{tr("geometry")};
  for (const auto& cls : Ontology::default_ontology().occupancy_classes())
    if (cls.id != kEmpty && cls.id != kIgnore) rows << QString::fromStdString(cls.name);
  table_->setRowCount(static_cast<int>(rows.size()));
  table_->setVerticalHeaderLabels(rows);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->setFocusPolicy(Qt::NoFocus);
  table_->setToolTip(tr("Click a class to show only its voxels in the prediction-against-truth layer"));
  connect(table_, &QTableWidget::cellClicked, this, [this](int row, int) {
    set_highlight(
        static_cast<uint8_t>(row == 0 || highlight_ == row ? 0 : row));  // rows follow class ids 1–8
  });
  update_table();
  return table_;
}

void OffoccController::set_checkpoint(const QString& folder) {
  QSettings().setValue("offocc/checkpoint", folder);
}

const OccupancyGrid* OffoccController::prediction(size_t scan) const {
  const auto it = predictions_.find(scan);
  return it == predictions_.end() ? nullptr : &it->second;
}

void OffoccController::set_prediction(size_t scan, OccupancyGrid prediction) {
  from_folder_.erase(scan);  // a run's result is kept
  add_prediction(scan, std::move(prediction));
  emit prediction_added(scan);
}

void OffoccController::set_predictions_folder(std::optional<std::filesystem::path> folder) {
  for (size_t scan : from_folder_) predictions_.erase(scan);
  from_folder_.clear();
  folder_ = std::move(folder);
}

bool OffoccController::load_folder_prediction(size_t scan, QString* why) {
  if (!folder_ || !session_.sequence() || predictions_.count(scan)) return true;
  const Sequence& sequence = session_.seq();
  const std::filesystem::path file = *folder_ / (layout::frame_name(sequence.frame(scan)) + ".npy");
  if (!std::filesystem::exists(file)) {
    *why = tr("no OFFOcc prediction for this scan in %1").arg(QString::fromStdString(folder_->string()));
    return false;
  }
  try {
    const OccupancyFormat format = read_labels_folder(*folder_).format.value_or(OccupancyFormat::WildOcc);
    OccupancyGrid grid = read_occupancy(file, format, session_.grid_spec(), sequence.ontology());
    for (size_t shown : from_folder_)
      predictions_.erase(shown);  // one folder grid in memory: the shown scan's
    from_folder_ = {scan};
    add_prediction(scan, std::move(grid));
    return true;
  } catch (const std::exception& e) {
    *why = QString::fromStdString(e.what());
    return false;
  }
}

void OffoccController::add_prediction(size_t scan, OccupancyGrid prediction) {
  if (!run_total_) run_total_ = std::make_unique<ConfusionMatrix>();
  if (const auto old = confusions_.find(scan); old != confusions_.end()) {
    run_total_->unmerge(*old->second);
    confusions_.erase(old);
  }
  if (auto reference = session_.reference_grid(scan)) {
    auto cm = std::make_unique<ConfusionMatrix>();
    cm->add(*reference, prediction);
    run_total_->merge(*cm);
    confusions_[scan] = std::move(cm);
  }
  predictions_[scan] = std::move(prediction);
  update_table();
}

// The run happens in the OFFOcc plugin (offocc_plugin.h), loaded at the
// first: the studio links no LibTorch, which took 0.55 s of every start.
bool OffoccController::run(QString* why) {
  const QString checkpoint = QSettings().value("offocc/checkpoint").toString();
  if (checkpoint.isEmpty()) {
    *why = tr("choose an OFFOcc checkpoint first: Pipeline › Choose OFFOcc checkpoint");
    return false;
  }
  if (!session_.has_scan() || job_.running()) {
    *why = job_.running() ? tr("a job is running") : tr("open a sequence first");
    return false;
  }
  const auto scan = static_cast<size_t>(session_.current_scan());
  auto result = std::make_shared<OccupancyGrid>();
  job_.start(tr("Running OFFOcc"), [result, ckpt = checkpoint.toStdString(), root = session_.seq().root(),
                                    scan](Progress& progress) {
    progress.begin("OFFOcc forward", 1);
    *result = predict_scan_in_plugin(ckpt, root, scan);
    progress.end();
  });
  auto connection = std::make_shared<QMetaObject::Connection>();
  *connection = connect(&job_, &BackgroundJob::finished, this,
                        [this, result, scan, connection](bool ok, bool cancelled, const QString& error) {
                          disconnect(*connection);
                          try {
                            if (ok)
                              set_prediction(scan, std::move(*result));
                            else
                              emit failed(cancelled ? tr("OFFOcc run cancelled") : error, cancelled);
                          } catch (const std::exception& e) {
                            emit failed(QString::fromStdString(e.what()), false);
                          }
                        });
  return true;
}

double OffoccController::iou(uint8_t cls, bool all_scans) const {
  const ConfusionMatrix* counts = nullptr;
  if (all_scans) {
    counts = run_total_.get();
  } else if (const auto it = confusions_.find(static_cast<size_t>(std::max(0, session_.current_scan())));
             session_.current_scan() >= 0 && it != confusions_.end()) {
    counts = it->second.get();
  }
  if (!counts || counts->total() == 0) return std::nan("");
  return 100 * (cls == 0 ? counts->geometry_iou() : counts->class_iou(cls));
}

void OffoccController::update_table() {
  if (!table_) return;
  for (int row = 0; row < table_->rowCount(); ++row)
    for (int column = 0; column < 2; ++column) {
      const double value = iou(static_cast<uint8_t>(row), column == 1);
      auto* item = new QTableWidgetItem(std::isnan(value) ? QString("–") : QString::number(value, 'f', 1));
      if (row == highlight_ && row != 0) item->setBackground(QColor(255, 230, 120));
      table_->setItem(row, column, item);
    }
}

void OffoccController::set_highlight(uint8_t cls) {
  highlight_ = cls;
  update_table();
  emit highlight_changed(cls);
}

void OffoccController::clear() {
  predictions_.clear();
  from_folder_.clear();
  folder_.reset();
  confusions_.clear();
  run_total_.reset();
  highlight_ = 0;
  update_table();
}

}  // namespace wildocc
