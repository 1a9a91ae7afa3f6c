#include "widgets/views/opengl_setup.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkOpenGLRenderWindow.h>
#include <QSurfaceFormat>

#include "core/common/heap_policy.h"

namespace wildocc {
void configure_opengl_surface() {
  // No multisampling: under Mesa llvmpipe MSAA ×8 doubles the frame time
  // (MEASURED.md); bench_render prints the figures with it off.
  vtkOpenGLRenderWindow::SetGlobalMaximumNumberOfMultiSamples(0);
  QSurfaceFormat format = QVTKOpenGLNativeWidget::defaultFormat();
  format.setSamples(0);
  QSurfaceFormat::setDefaultFormat(format);
  // llvmpipe allocates and frees ~10 MB of blocks a frame for a scan's 68 k
  // points; glibc trimmed the heap's top after each, and the next frame
  // faulted it in again: 2,630 page faults and 40 ms a frame (10 ms once
  // glibc's own threshold grew, after 14 back-to-back frames, never while the
  // frames came 100 ms apart). Kept, every frame is the fast one (bench_render).
  keep_freed_memory_on_the_heap(size_t{32} << 20, size_t{64} << 20);
}
}  // namespace wildocc
