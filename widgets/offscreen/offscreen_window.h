#pragma once
// Rendering with no X server at all: an OpenGL context made by the program
// (Mesa through EGL's surfaceless platform, or OSMesa) driving a
// vtkGenericOpenGLRenderWindow. Debian's VTK has no OSMesa or EGL window of
// its own (MEASURED.md).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

class vtkRenderer;

namespace wildocc {

class OffscreenGlContext;

enum class GlBackend { Egl, OsMesa };

// "egl" or "osmesa"; throws Error for anything else.
GlBackend parse_gl_backend(const std::string& name);
std::string gl_backend_name(GlBackend backend);
// The order a window tries when none is asked for: EGL first (Mesa's EGL can
// reach a GPU's driver where there is one; OSMesa is software rendering only;
// on llvmpipe both take 0.25 s for a 1280x800 render and give the same
// pixels, docs/studio.md), then OSMesa.
inline constexpr GlBackend kGlBackendOrder[] = {GlBackend::Egl, GlBackend::OsMesa};

class OffscreenWindow {
 public:
  // With a backend: that one, or Error saying why it cannot start. Without:
  // the first of kGlBackendOrder that starts; Error naming each one's failure.
  OffscreenWindow(int width, int height, std::optional<GlBackend> backend = std::nullopt);
  ~OffscreenWindow();
  void add_renderer(vtkRenderer* renderer);
  // Renders and returns RGB rows, top row first.
  std::vector<uint8_t> render_rgb();
  int width() const { return width_; }
  int height() const { return height_; }
  GlBackend backend() const { return backend_; }
  // "4.5 (Core Profile) Mesa 22.3.6 on llvmpipe (…)" of the current context.
  static std::string describe_gl();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_, height_;
  GlBackend backend_ = GlBackend::Egl;
};

// Writes RGB rows (top first) as a PNG (VTK's writer, atomically).
void write_png(const std::string& file, const std::vector<uint8_t>& rgb, int width, int height);

}  // namespace wildocc
