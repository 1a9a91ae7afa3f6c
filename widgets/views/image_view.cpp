#include "widgets/views/image_view.h"

#include <QPainter>
#include <QResizeEvent>

namespace wildocc {

ImageView::ImageView(QWidget* parent) : QLabel(parent) {
  setAlignment(Qt::AlignCenter);
  setMinimumSize(160, 100);
  setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);
  show_image({});
}

void ImageView::show_image(const QString& path) {
  show_image(path.isEmpty() ? QImage() : QImage(path), path);
}

void ImageView::show_image(const QImage& image, const QString& path) {
  pixmap_ = QPixmap::fromImage(image);
  if (pixmap_.isNull()) {
    setPixmap({});
    setText(path.isEmpty() ? tr("no image for this scan") : tr("cannot read %1").arg(path));
    return;
  }
  rescale();
}

void ImageView::set_overlay(std::vector<QPointF> points, std::vector<QColor> colors) {
  points_ = std::move(points);
  colors_ = std::move(colors);
  if (!pixmap_.isNull()) rescale();
}

void ImageView::set_overlay_opacity(double opacity) {
  opacity_ = std::clamp(opacity, 0.0, 1.0);
  if (!pixmap_.isNull()) rescale();
}

QImage ImageView::composed() const {
  QImage image = pixmap_.toImage().convertToFormat(QImage::Format_RGB888);
  if (image.isNull() || points_.empty() || opacity_ <= 0) return image;
  QPainter painter(&image);
  painter.setOpacity(opacity_);
  painter.setPen(Qt::NoPen);
  const double size = std::max(2.0, image.width() / 400.0);
  for (size_t i = 0; i < points_.size(); ++i)
    painter.fillRect(QRectF(points_[i].x() - size / 2, points_[i].y() - size / 2, size, size), colors_[i]);
  return image;
}

void ImageView::resizeEvent(QResizeEvent* event) {
  QLabel::resizeEvent(event);
  if (!pixmap_.isNull()) rescale();
}

void ImageView::rescale() {
  setPixmap(QPixmap::fromImage(composed()).scaled(size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
}

}  // namespace wildocc
