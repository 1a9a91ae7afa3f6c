#pragma once
// Rendering with no X server at all: a Mesa OpenGL context made by the
// program (EGL, surfaceless platform, a pbuffer surface) driving a
// vtkGenericOpenGLRenderWindow. Debian's VTK has no OSMesa or EGL window of
// its own (MEASURED.md).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

class vtkRenderer;

namespace wildocc {

class EglWindow {
 public:
  // Throws Error when no EGL display or OpenGL 3.2 core context can be made.
  EglWindow(int width, int height);
  ~EglWindow();
  void add_renderer(vtkRenderer* renderer);
  // Renders and returns RGB rows, top row first.
  std::vector<uint8_t> render_rgb();
  int width() const { return width_; }
  int height() const { return height_; }
  static std::string describe_gl();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
};

// Writes RGB rows (top first) as a PNG (VTK's writer, atomically).
void write_png(const std::string& file, const std::vector<uint8_t>& rgb, int width, int height);

}  // namespace wildocc
