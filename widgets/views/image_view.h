#pragma once
// The scan's camera image, scaled to the widget (aspect kept), with an
// optional overlay of projected points (LiDAR points or voxel centres)
// drawn in their class colours at a chosen opacity.
#include <QColor>
#include <QLabel>
#include <QPixmap>
#include <QPointF>
#include <vector>

namespace wildocc {

class ImageView : public QLabel {
  Q_OBJECT
 public:
  explicit ImageView(QWidget* parent = nullptr);
  // Empty path: shows "no image for this scan".
  void show_image(const QString& path);
  // An image decoded already (off the GUI thread); a null one with a path is
  // reported as unreadable.
  void show_image(const QImage& image, const QString& path);
  // Pixel positions in the image's own pixels.
  void set_overlay(std::vector<QPointF> points, std::vector<QColor> colors);
  void set_overlay_opacity(double opacity);
  double overlay_opacity() const { return opacity_; }
  // The image with its overlay at full resolution (tests, screenshots).
  QImage composed() const;

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void rescale();
  QPixmap pixmap_;
  std::vector<QPointF> points_;
  std::vector<QColor> colors_;
  double opacity_ = 0.8;
};

}  // namespace wildocc
