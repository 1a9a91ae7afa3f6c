#pragma once
// The Undo history dock's clicks, through LabelEditor::go_to: QUndoView would
// move the stack's index itself, running undo steps on scans whose locks
// another labeller holds (core/editing/scan_locks.h). A refusal is reported.
#include <QObject>
#include <QString>
#include <functional>

class QUndoView;

namespace wildocc {

class LabelEditor;

class HistoryClicks : public QObject {
 public:
  HistoryClicks(QUndoView* view, LabelEditor& editor, std::function<void(const QString&)> report);
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  QUndoView* view_;
  LabelEditor& editor_;
  std::function<void(const QString&)> report_;
};

}  // namespace wildocc
