#include "widgets/views/image_view.h"

#include <QResizeEvent>

namespace wildocc {

ImageView::ImageView(QWidget* parent) : QLabel(parent) {
  setAlignment(Qt::AlignCenter);
  setMinimumSize(160, 100);
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
  show_image({});
}

void ImageView::show_image(const QString& path) {
  pixmap_ = path.isEmpty() ? QPixmap() : QPixmap(path);
  if (pixmap_.isNull()) {
    setPixmap({});
    setText(path.isEmpty() ? tr("no image for this scan") : tr("cannot read %1").arg(path));
    return;
  }
  rescale();
}

void ImageView::resizeEvent(QResizeEvent* event) {
  QLabel::resizeEvent(event);
  if (!pixmap_.isNull()) rescale();
}

void ImageView::rescale() { setPixmap(pixmap_.scaled(size(), Qt::KeepAspectRatio, Qt::SmoothTransformation)); }

}  // namespace wildocc
