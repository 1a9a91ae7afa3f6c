#include "widgets/views/opengl_setup.h"

#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkOpenGLRenderWindow.h>

namespace wildocc {
void configure_opengl_surface() {
  // No multisampling: under Mesa llvmpipe MSAA ×8 doubles the frame time
  // (MEASURED.md); bench_render prints the figures with it off.
  vtkOpenGLRenderWindow::SetGlobalMaximumNumberOfMultiSamples(0);
  QSurfaceFormat format = QVTKOpenGLNativeWidget::defaultFormat();
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
}
}  // namespace wildocc
