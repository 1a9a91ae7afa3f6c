// The window's jobs and review queue: OFFOcc runs and scores, Pipeline ›
// Generate (through the unsaved-edits rule), and the review queue's walk —
// each forwarded to the part that owns it (jobs/, panels/review_panel).
#include <QFileInfo>
#include <QLabel>

#include "app/studio/jobs/offocc_controller.h"
#include "app/studio/jobs/pipeline_controller.h"
#include "app/studio/main_window.h"
#include "app/studio/panels/review_panel.h"
#include "app/studio/session/studio_session.h"
#include "widgets/jobs/background_job.h"

namespace wildocc {

// ---- OFFOcc, the pipeline ------------------------------------------------

void MainWindow::set_offocc_checkpoint(const QString& folder) {
  offocc_->set_checkpoint(folder);
}
void MainWindow::set_prediction(size_t scan, OccupancyGrid prediction) {
  offocc_->set_prediction(scan, std::move(prediction));
}
std::optional<QString> MainWindow::set_predictions_folder(const QString& folder) {
  if (!sequence()) return tr("--predictions %1: open a sequence first").arg(folder);
  if (!QFileInfo(folder).isDir()) return tr("%1: folder does not exist").arg(folder);
  offocc_->set_predictions_folder(std::filesystem::path(folder.toStdString()));
  QString why;
  if (session_->has_scan() && !offocc_->load_folder_prediction(static_cast<size_t>(current_scan()), &why))
    return why;
  load_grid();
  return std::nullopt;
}
bool MainWindow::has_prediction(size_t scan) const {
  return offocc_->prediction(scan) != nullptr;
}
double MainWindow::prediction_iou(uint8_t cls, bool all_scans) const {
  return offocc_->iou(cls, all_scans);
}
void MainWindow::highlight_class(uint8_t cls) {
  offocc_->set_highlight(cls);
}
QTableWidget* MainWindow::iou_table() const {
  return offocc_->table();
}

bool MainWindow::run_offocc() {
  QString why;
  if (offocc_->run(&why)) return true;
  status_->setText(why);
  return false;
}

void MainWindow::generate_current_window(const QString& out) {
  if (!session_->has_scan() || job_->running()) return;
  // The result replaces the open labels: unsaved edits are settled first.
  if (!settle_unsaved_edits()) return;
  QString why;
  if (!pipeline_->start(out, &why)) status_->setText(why);
}

// ---- the review queue ----------------------------------------------------

void MainWindow::set_review_threshold(double threshold) {
  review_panel_->set_threshold(threshold);
}
size_t MainWindow::review_queue_size() const {
  return review_panel_->size();
}
size_t MainWindow::reviewed_count() const {
  return review_panel_->reviewed_count();
}
void MainWindow::review_step(int delta) {
  review_panel_->step(delta);
}
std::optional<VoxelIndex> MainWindow::review_current() const {
  return review_panel_->current();
}

}  // namespace wildocc
