#include "app/studio/panels/clip_panel.h"

#include <QCheckBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <algorithm>

namespace wildocc {

ClipPanel::ClipPanel(QWidget* parent) : QWidget(parent) {
  auto* form = new QFormLayout(this);
  check_ = new QCheckBox(tr("Hide voxels outside the box"), this);
  check_->setFocusPolicy(Qt::NoFocus);
  form->addRow(check_);
  const char* axes[3] = {"i (x)", "j (y)", "k (z)"};
  for (size_t a = 0; a < 3; ++a) {
    auto* row = new QWidget(this);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    for (size_t end = 0; end < 2; ++end) {
      QSpinBox* spin = spins_[2 * a + end] = new QSpinBox(row);
      h->addWidget(spin);
      connect(spin, qOverload<int>(&QSpinBox::valueChanged), this, [this] {
        if (check_->isChecked()) update_box();
      });
    }
    form->addRow(tr(axes[a]), row);
  }
  connect(check_, &QCheckBox::toggled, this, &ClipPanel::update_box);
  auto* buttons = new QWidget(this);
  auto* h = new QHBoxLayout(buttons);
  h->setContentsMargins(0, 0, 0, 0);
  auto* relabel = new QPushButton(tr("Relabel box"), buttons);
  auto* clear = new QPushButton(tr("Clear box"), buttons);
  auto* accept = new QPushButton(tr("Accept prediction"), buttons);
  relabel->setToolTip(
      tr("The box's shown voxels take the Edit panel's class (locks and 'only relabel' apply)"));
  accept->setToolTip(
      tr("The box's shown voxels take OFFOcc's prediction (occupied or empty), marked as accepted"));
  for (QPushButton* b : {relabel, clear, accept}) b->setFocusPolicy(Qt::NoFocus);
  h->addWidget(relabel);
  h->addWidget(clear);
  connect(relabel, &QPushButton::clicked, this, &ClipPanel::relabel_requested);
  connect(clear, &QPushButton::clicked, this, &ClipPanel::clear_requested);
  connect(accept, &QPushButton::clicked, this, &ClipPanel::accept_prediction_requested);
  form->addRow(buttons);
  form->addRow(accept);  // its own row: the dock keeps its width
  set_grid(GridSpec::paper_default());
}

void ClipPanel::set_grid(const GridSpec& spec) {
  for (size_t a = 0; a < 3; ++a)
    for (size_t end = 0; end < 2; ++end) {
      const QSignalBlocker block(spins_[2 * a + end]);
      spins_[2 * a + end]->setRange(0, spec.dims[a] - 1);
      if (end == 1 && !check_->isChecked()) spins_[2 * a + end]->setValue(spec.dims[a] - 1);
    }
}

VoxelBox ClipPanel::spun_box() const {
  VoxelBox box;
  for (size_t a = 0; a < 3; ++a) {
    box.first[a] = std::min(spins_[2 * a]->value(), spins_[2 * a + 1]->value());
    box.second[a] = std::max(spins_[2 * a]->value(), spins_[2 * a + 1]->value());
  }
  return box;
}

void ClipPanel::update_box() {
  if (check_->isChecked())
    clip_ = spun_box();
  else
    clip_.reset();
  emit box_changed();
}

void ClipPanel::set_box(const std::optional<VoxelBox>& box) {
  if (box)
    for (size_t a = 0; a < 3; ++a) {
      const QSignalBlocker b0(spins_[2 * a]), b1(spins_[2 * a + 1]);
      spins_[2 * a]->setValue(box->first[a]);
      spins_[2 * a + 1]->setValue(box->second[a]);
    }
  const QSignalBlocker block(check_);
  check_->setChecked(box.has_value());
  update_box();
}

void ClipPanel::toggle() {
  check_->toggle();
}

}  // namespace wildocc
