#pragma once
// OFFOcc in the studio: the checkpoint (setting offocc/checkpoint), a run on
// the current scan in the background, the predictions kept per scan, and the
// per-class IoU table (this scan / all scans run) against the ground truth.
#include <QObject>
#include <QString>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "core/grid/occupancy_grid.h"

class QTableWidget;
class QWidget;

namespace wildocc {

class BackgroundJob;
class ConfusionMatrix;
class StudioSession;

class OffoccController : public QObject {
  Q_OBJECT
 public:
  OffoccController(StudioSession& session, BackgroundJob& job, QObject* parent = nullptr);
  ~OffoccController() override;

  QTableWidget* build_table(QWidget* parent);
  QTableWidget* table() const { return table_; }
  void set_checkpoint(const QString& folder);
  // Starts a run on the current scan; false with `why` when it cannot start.
  bool run(QString* why);
  void set_prediction(size_t scan, OccupancyGrid prediction);
  // A folder of `wildocc infer` predictions (NNNNNN.npy): each scan's is read
  // when the scan is shown (load_folder_prediction), on the session's grid,
  // and only the shown one's grid is kept (its IoU counts stay for the table).
  void set_predictions_folder(std::optional<std::filesystem::path> folder);
  const std::optional<std::filesystem::path>& predictions_folder() const { return folder_; }
  // Reads the scan's prediction from the folder unless it is in memory; false
  // with `why` when the folder has none for it or it cannot be read.
  bool load_folder_prediction(size_t scan, QString* why);
  const std::map<size_t, OccupancyGrid>& predictions() const { return predictions_; }
  const OccupancyGrid* prediction(size_t scan) const;
  // IoU (%) of a class for the current scan / over all scans run; NaN when undefined. Class 0: geometry.
  double iou(uint8_t cls, bool all_scans) const;
  uint8_t highlight() const { return highlight_; }
  void set_highlight(uint8_t cls);
  void update_table();
  // Predictions belong to a sequence: forgotten when another opens.
  void clear();

 signals:
  void prediction_added(size_t scan);
  void highlight_changed(uint8_t cls);
  void failed(const QString& message, bool cancelled);

 private:
  StudioSession& session_;
  BackgroundJob& job_;
  void add_prediction(size_t scan, OccupancyGrid prediction);
  std::map<size_t, OccupancyGrid> predictions_;
  std::optional<std::filesystem::path> folder_;
  std::set<size_t> from_folder_;  // predictions_ read from folder_ (released when another is shown)
  std::map<size_t, std::unique_ptr<ConfusionMatrix>> confusions_;
  // Their sum, kept as predictions come and go: the table's "all run" column
  // reads it instead of summing every scan's 64 k counts 18 times a switch.
  std::unique_ptr<ConfusionMatrix> run_total_;
  uint8_t highlight_ = 0;
  QTableWidget* table_ = nullptr;
};

}  // namespace wildocc
