// An EGL context on Mesa's surfaceless platform, drawing into a pbuffer.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "core/common/error.h"
#include "widgets/offscreen/gl_context.h"

namespace wildocc {
namespace {

class EglContext final : public OffscreenGlContext {
 public:
  // Separate from the constructor so that the destructor releases what a
  // failed open made.
  void open(int width, int height) {
    auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw Error("EGL: eglGetPlatformDisplayEXT is missing (install libegl-mesa0)");
    display_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
      display_ = EGL_NO_DISPLAY;
      throw Error("EGL: cannot open Mesa's surfaceless display (install libegl-mesa0)");
    }
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                        EGL_PBUFFER_BIT,
                                        EGL_RED_SIZE,
                                        8,
                                        EGL_GREEN_SIZE,
                                        8,
                                        EGL_BLUE_SIZE,
                                        8,
                                        EGL_ALPHA_SIZE,
                                        8,
                                        EGL_DEPTH_SIZE,
                                        24,
                                        EGL_RENDERABLE_TYPE,
                                        EGL_OPENGL_BIT,
                                        EGL_NONE};
    EGLConfig config;
    EGLint configs = 0;
    if (!eglChooseConfig(display_, config_attributes, &config, 1, &configs) || configs == 0)
      throw Error("EGL: no RGBA8 + depth pbuffer configuration");
    const EGLint surface_attributes[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
    surface_ = eglCreatePbufferSurface(display_, config, surface_attributes);
    eglBindAPI(EGL_OPENGL_API);
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                         3,
                                         EGL_CONTEXT_MINOR_VERSION,
                                         2,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                         EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attributes);
    if (surface_ == EGL_NO_SURFACE || context_ == EGL_NO_CONTEXT)
      throw Error("EGL: cannot create an OpenGL 3.2 core context");
  }

  ~EglContext() override {
    if (display_ == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    eglTerminate(display_);
  }

  void make_current() override { eglMakeCurrent(display_, surface_, surface_, context_); }
  bool is_current() const override { return eglGetCurrentContext() == context_; }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLSurface surface_ = EGL_NO_SURFACE;
  EGLContext context_ = EGL_NO_CONTEXT;
};

}  // namespace

std::unique_ptr<OffscreenGlContext> make_egl_context(int width, int height) {
  auto context = std::make_unique<EglContext>();
  context->open(width, height);
  return context;
}

}  // namespace wildocc
