#include "app/studio/panels/history_clicks.h"

#include <QMouseEvent>
#include <QUndoView>

#include "app/studio/label_editor.h"

namespace wildocc {

HistoryClicks::HistoryClicks(QUndoView* view, LabelEditor& editor, std::function<void(const QString&)> report)
    : QObject(view), view_(view), editor_(editor), report_(std::move(report)) {
  view_->viewport()->installEventFilter(this);
}

bool HistoryClicks::eventFilter(QObject* watched, QEvent* event) {
  const bool click = event->type() == QEvent::MouseButtonPress || event->type() == QEvent::MouseButtonDblClick;
  if (watched != view_->viewport() || !click) return QObject::eventFilter(watched, event);
  const QModelIndex row = view_->indexAt(static_cast<QMouseEvent*>(event)->pos());
  if (!row.isValid()) return true;
  try {
    editor_.go_to(row.row());  // row 0 is the opened state, row n the state after step n
  } catch (const std::exception& e) {
    report_(QObject::tr("undo stopped: %1").arg(QString::fromStdString(e.what())));
  }
  return true;  // the view never moves the stack itself
}

}  // namespace wildocc
