#include "app/studio/panels/camera_panel.h"

#include <QSlider>
#include <QVBoxLayout>

#include "widgets/views/image_view.h"

namespace wildocc {

CameraPanel::CameraPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  image_view_ = new ImageView(this);
  auto* opacity = new QSlider(Qt::Horizontal, this);
  opacity->setRange(0, 100);
  opacity->setValue(80);
  opacity->setFocusPolicy(Qt::NoFocus);
  opacity->setToolTip(tr("Opacity of the projected points"));
  connect(opacity, &QSlider::valueChanged, this,
          [this](int v) { image_view_->set_overlay_opacity(v / 100.0); });
  layout->addWidget(image_view_, 1);
  layout->addWidget(opacity);
}

}  // namespace wildocc
