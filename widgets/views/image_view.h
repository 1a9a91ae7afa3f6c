#pragma once
// The scan's camera image, scaled to the widget, aspect kept.
#include <QLabel>
#include <QPixmap>

namespace wildocc {

class ImageView : public QLabel {
  Q_OBJECT
 public:
  explicit ImageView(QWidget* parent = nullptr);
  // Empty path: shows "no image for this scan".
  void show_image(const QString& path);

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void rescale();
  QPixmap pixmap_;
};

}  // namespace wildocc
