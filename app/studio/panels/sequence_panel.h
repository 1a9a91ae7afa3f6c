#pragma once
// The Sequence dock: the scan list and the timeline under it.
#include <QWidget>

class QListWidget;
class QSlider;

namespace wildocc {

class SequencePanel : public QWidget {
  Q_OBJECT
 public:
  explicit SequencePanel(QWidget* parent = nullptr);
  void set_scans(const QStringList& names);
  // A note after each scan's name ("mIoU 82.1 · RayIoU 94.0", from the
  // labels folder's per-scan CSV); an empty list clears them.
  void set_notes(const QStringList& notes);
  QString item_text(int row) const;
  // Shows `index` as current without emitting scan_chosen.
  void set_current(int index);
  QListWidget* list() const { return list_; }

 signals:
  void scan_chosen(int index);

 private:
  QListWidget* list_ = nullptr;
  QStringList names_;
  QSlider* timeline_ = nullptr;
};

}  // namespace wildocc
