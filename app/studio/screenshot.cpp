#include "app/studio/screenshot.h"

#include <QApplication>
#include <QFileInfo>
#include <QImage>
#include <QPixmap>
#include <QSaveFile>
#include <cstdio>

#include "app/studio/main_window.h"
#include "widgets/views/scene_view.h"

namespace wildocc {

namespace {
bool is_uniform(const QImage& image) {
  if (image.isNull()) return true;
  const QRgb first = image.pixel(0, 0);
  for (int y = 0; y < image.height(); y += 5)
    for (int x = 0; x < image.width(); x += 5)
      if (image.pixel(x, y) != first) return false;
  return true;
}
}  // namespace

bool write_screenshot(MainWindow& window, const QString& file) {
  window.show();
  for (int i = 0; i < 5; ++i) QApplication::processEvents();
  if (is_uniform(window.scene_view()->grab_frame())) {
    std::fprintf(stderr, "error: the 3D view rendered a uniform image (no working OpenGL context?)\n");
    return false;
  }
  const QImage frame = window.grab().toImage();
  // QSaveFile: a temporary file renamed over the target on commit, like core's write_file_atomically.
  QSaveFile out(file);
  const QByteArray format = QFileInfo(file).suffix().toLower().toLatin1();
  if (!out.open(QIODevice::WriteOnly) || !frame.save(&out, format.isEmpty() ? "PNG" : format.constData()) ||
      !out.commit()) {
    std::fprintf(stderr, "error: cannot write %s\n", qPrintable(file));
    return false;
  }
  std::printf("wrote %s (%dx%d)\n", qPrintable(file), frame.width(), frame.height());
  return true;
}

}  // namespace wildocc
