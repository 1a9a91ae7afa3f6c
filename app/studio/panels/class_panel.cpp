#include "app/studio/panels/class_panel.h"

#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QTreeWidget>
#include <QVBoxLayout>

#include "core/ontology/ontology.h"

namespace wildocc {

ClassPanel::ClassPanel(QWidget* parent) : QWidget(parent) {
  legend_ = new QTreeWidget(this);
  legend_->setHeaderLabels({tr("class"), tr("voxels"), tr("lock")});
  legend_->setRootIsDecorated(false);
  legend_->setFocusPolicy(Qt::NoFocus);
  for (const auto& cls : Ontology::default_ontology().occupancy_classes()) {
    if (cls.id == kEmpty || cls.id == kIgnore) continue;
    auto* item = new QTreeWidgetItem(legend_, {QString::fromStdString(cls.name), "0"});
    item->setData(0, Qt::UserRole, cls.id);
    item->setCheckState(0, Qt::Checked);
    item->setCheckState(2, Qt::Unchecked);
    item->setToolTip(0, tr("hidden classes are neither drawn nor changed by any edit"));
    item->setToolTip(2, tr("locked classes are never overwritten by an edit"));
    QPixmap swatch(12, 12);
    swatch.fill(QColor(cls.color[0], cls.color[1], cls.color[2]));
    item->setIcon(0, QIcon(swatch));
  }
  connect(legend_, &QTreeWidget::itemChanged, this, &ClassPanel::filter_changed);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(legend_, 1);
  slice_label_ = new QLabel(tr("z-slice: all layers"), this);
  z_slider_ = new QSlider(Qt::Horizontal, this);
  z_slider_->setFocusPolicy(Qt::NoFocus);
  z_slider_->setToolTip(tr("Hide voxels above this layer (they are not edited either)"));
  connect(z_slider_, &QSlider::valueChanged, this, [this](int k) {
    z_slice_ = k >= z_slider_->maximum() ? -1 : k;
    slice_label_->setText(z_slice_ < 0 ? tr("z-slice: all layers")
                                       : tr("z-slice: layers 0–%1 (z < %2 m)")
                                             .arg(k)
                                             .arg(spec_.min.z() + (k + 1) * spec_.voxel_size, 0, 'f', 1));
    emit filter_changed();
  });
  layout->addWidget(slice_label_);
  layout->addWidget(z_slider_);
  set_grid(spec_);
}

void ClassPanel::set_grid(const GridSpec& spec) {
  spec_ = spec;
  {
    const QSignalBlocker block(z_slider_);
    z_slider_->setRange(0, spec.dims[2] - 1);
  }
  set_z_slice(-1);
}

void ClassPanel::set_z_slice(int k) {
  const int value = k < 0 ? z_slider_->maximum() : k;
  if (z_slider_->value() != value) {
    z_slider_->setValue(value);  // emits filter_changed through valueChanged
  } else {
    z_slice_ = k < 0 || k >= z_slider_->maximum() ? -1 : k;
    emit filter_changed();
  }
}

void ClassPanel::set_counts(const std::optional<std::array<size_t, 256>>& counts) {
  const QSignalBlocker block(legend_);
  for (int r = 0; r < legend_->topLevelItemCount(); ++r) {
    QTreeWidgetItem* item = legend_->topLevelItem(r);
    const auto id = static_cast<size_t>(item->data(0, Qt::UserRole).toInt());
    item->setText(1, counts ? QString::number((*counts)[id]) : "–");
  }
}

VoxelFilter ClassPanel::filter() const {
  VoxelFilter filter;
  if (z_slice_ >= 0) filter.k_max = z_slice_;
  for (int r = 0; r < legend_->topLevelItemCount(); ++r) {
    QTreeWidgetItem* item = legend_->topLevelItem(r);
    filter.visible[static_cast<size_t>(item->data(0, Qt::UserRole).toInt())] =
        item->checkState(0) == Qt::Checked;
  }
  return filter;
}

EditRules ClassPanel::lock_rules() const {
  EditRules rules;
  for (int r = 0; r < legend_->topLevelItemCount(); ++r) {
    QTreeWidgetItem* item = legend_->topLevelItem(r);
    rules.locked[static_cast<size_t>(item->data(0, Qt::UserRole).toInt())] =
        item->checkState(2) == Qt::Checked;
  }
  return rules;
}

}  // namespace wildocc
