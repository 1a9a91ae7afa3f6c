#include "widgets/views/opengl_setup.h"

#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>

namespace wildocc {
void configure_opengl_surface() { QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat()); }
}  // namespace wildocc
