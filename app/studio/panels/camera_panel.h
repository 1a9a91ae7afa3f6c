#pragma once
// The Camera dock: the scan's image with the projected points, and their opacity.
#include <QWidget>

namespace wildocc {

class ImageView;

class CameraPanel : public QWidget {
  Q_OBJECT
 public:
  explicit CameraPanel(QWidget* parent = nullptr);
  ImageView* image_view() const { return image_view_; }

 private:
  ImageView* image_view_ = nullptr;
};

}  // namespace wildocc
