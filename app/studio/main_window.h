#pragma once
// The studio's main window: a sequence panel (scan list, timeline, play),
// the 3D view of the current scan and the camera image.
#include <QMainWindow>
#include <memory>
#include <optional>

#include "core/grid/grid_spec.h"
#include "core/rellis/sequence.h"

class QListWidget;
class QSlider;
class QTimer;
class QLabel;
class QAction;

namespace wildocc {

class CloudView;
class ImageView;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  // Opens a sequence; on bad input shows the error (when interactive) and
  // returns it. Returns empty on success.
  std::optional<QString> open_sequence(const QString& folder, bool interactive = true);
  void show_scan(int index);
  int current_scan() const { return current_; }
  const Sequence* sequence() const { return sequence_ ? &*sequence_ : nullptr; }
  CloudView* cloud_view() const { return cloud_view_; }
  QListWidget* scan_list() const { return scan_list_; }

 private:
  void build_actions();
  void build_docks();
  void choose_sequence();
  void step(int delta);
  void toggle_play();
  void update_title();

  std::optional<Sequence> sequence_;
  GridSpec grid_;
  int current_ = -1;
  CloudView* cloud_view_ = nullptr;
  ImageView* image_view_ = nullptr;
  QListWidget* scan_list_ = nullptr;
  QSlider* timeline_ = nullptr;
  QTimer* play_timer_ = nullptr;
  QLabel* status_ = nullptr;
  QAction* play_action_ = nullptr;
};

}  // namespace wildocc
