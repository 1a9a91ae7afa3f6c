#pragma once
// The OpenGL contexts an OffscreenWindow can draw with, each made by the
// program itself with no X server: Mesa's EGL (surfaceless platform, a
// pbuffer) or OSMesa (a context rendering into a buffer in memory). Internal
// to widgets/offscreen; users pick one through OffscreenWindow.
#include <memory>
#include <string>

namespace wildocc {

class OffscreenGlContext {
 public:
  virtual ~OffscreenGlContext() = default;
  virtual void make_current() = 0;
  virtual bool is_current() const = 0;
};

// Each throws Error saying what is missing when its context cannot be made.
std::unique_ptr<OffscreenGlContext> make_egl_context(int width, int height);
std::unique_ptr<OffscreenGlContext> make_osmesa_context(int width, int height);

}  // namespace wildocc
