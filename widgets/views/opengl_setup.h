#pragma once
namespace wildocc {
// Sets the default OpenGL surface format VTK's Qt widget needs, and the heap
// policy a software renderer's frames need; call before constructing the
// QApplication.
void configure_opengl_surface();
}  // namespace wildocc
