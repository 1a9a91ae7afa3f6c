#include "app/studio/panels/sequence_panel.h"

#include <QListWidget>
#include <QSignalBlocker>
#include <QSlider>
#include <QVBoxLayout>
#include <algorithm>

namespace wildocc {

SequencePanel::SequencePanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  list_ = new QListWidget(this);
  timeline_ = new QSlider(Qt::Horizontal, this);
  // Arrow keys step through scans wherever the focus is; the list and the
  // slider would otherwise take them.
  list_->setFocusPolicy(Qt::NoFocus);
  timeline_->setFocusPolicy(Qt::NoFocus);
  layout->addWidget(list_);
  layout->addWidget(timeline_);
  connect(list_, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row >= 0) emit scan_chosen(row);
  });
  connect(timeline_, &QSlider::valueChanged, this, &SequencePanel::scan_chosen);
}

void SequencePanel::set_scans(const QStringList& names) {
  const QSignalBlocker block_list(list_), block_timeline(timeline_);
  list_->clear();
  list_->addItems(names);
  names_ = names;
  timeline_->setRange(0, std::max(0, static_cast<int>(names.size()) - 1));
}

void SequencePanel::set_notes(const QStringList& notes) {
  for (int row = 0; row < list_->count() && row < names_.size(); ++row) {
    const QString note = row < notes.size() ? notes[row] : QString();
    list_->item(row)->setText(note.isEmpty() ? names_[row] : names_[row] + "   " + note);
    list_->item(row)->setToolTip(note.isEmpty() ? QString() : tr("%1: %2 (from the labels folder's per-scan CSV, eval --per-scan)").arg(names_[row], note));
  }
}

QString SequencePanel::item_text(int row) const { return row >= 0 && row < list_->count() ? list_->item(row)->text() : QString(); }

void SequencePanel::set_current(int index) {
  const QSignalBlocker block_list(list_), block_timeline(timeline_);
  list_->setCurrentRow(index);
  timeline_->setValue(index);
}

}  // namespace wildocc
