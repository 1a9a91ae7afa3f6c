#pragma once
namespace wildocc {
// Sets the default OpenGL surface format VTK's Qt widget needs; call before
// constructing the QApplication.
void configure_opengl_surface();
}  // namespace wildocc
