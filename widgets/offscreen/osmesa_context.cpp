// An OSMesa context: Mesa rendering into a buffer in memory, no display and no
// EGL. Two things make it work beside Debian's GLVND libGL and its GLX-built
// GLEW (measured with VTK 9.1, Mesa 22.3):
//  - wildocc-render links libOSMesa before libGL/libOpenGL, so the OpenGL 1.1
//    functions VTK calls directly bind to OSMesa's (GLVND's would draw
//    nothing without a GLX or EGL context). OSMesa's entry points dispatch
//    through Mesa's shared glapi, so an EGL context works through them too.
//  - GLEW loads every later entry point through glXGetProcAddressARB, defined
//    below in the executable: while an OSMesa context is in use it answers from
//    OSMesaGetProcAddress, and null for GLX's own functions (OSMesa would hand
//    out a stub that raises GL_INVALID_OPERATION, which VTK's context start
//    then takes for a broken context and never draws).
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <atomic>
#include <cstring>
#include <vector>

#include "core/common/error.h"
#include "widgets/offscreen/gl_context.h"

namespace wildocc {
namespace {

// While an OSMesa context is in use, GLEW is answered from OSMesa (below).
std::atomic<bool> osmesa_entry_points{false};

using ProcAddress = void (*)();
using GetProcAddress = ProcAddress (*)(const unsigned char*);

ProcAddress system_proc_address(const unsigned char* name) {
  static const auto real = reinterpret_cast<GetProcAddress>(dlsym(RTLD_NEXT, "glXGetProcAddressARB"));
  return real ? real(name) : nullptr;
}

class OsMesaContext final : public OffscreenGlContext {
 public:
  void open(int width, int height) {
    width_ = width;
    height_ = height;
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              24,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              3,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              2,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (!context_) throw Error("OSMesa: cannot create an OpenGL 3.2 core context (install libosmesa6)");
    pixels_.assign(static_cast<size_t>(width) * height * 4, 0);
    osmesa_entry_points = true;
  }

  ~OsMesaContext() override {
    if (!context_) return;
    OSMesaDestroyContext(context_);
    osmesa_entry_points = false;
  }

  void make_current() override {
    if (!OSMesaMakeCurrent(context_, pixels_.data(), GL_UNSIGNED_BYTE, width_, height_))
      throw Error("OSMesa: cannot make the context current");
  }
  bool is_current() const override { return OSMesaGetCurrentContext() == context_; }

 private:
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> pixels_;  // OSMesa's colour buffer (VTK draws into its own framebuffer)
  int width_ = 0, height_ = 0;
};

}  // namespace

std::unique_ptr<OffscreenGlContext> make_osmesa_context(int width, int height) {
  auto context = std::make_unique<OsMesaContext>();
  context->open(width, height);
  return context;
}

}  // namespace wildocc

// GLEW's loader (see the top of this file). Exported from the executable, so
// it takes the place of libGLX's for every library of the process.
extern "C" __attribute__((visibility("default"))) wildocc::ProcAddress glXGetProcAddressARB(
    const unsigned char* name) {
  if (!wildocc::osmesa_entry_points) return wildocc::system_proc_address(name);
  if (std::strncmp(reinterpret_cast<const char*>(name), "glX", 3) == 0) return nullptr;
  return reinterpret_cast<wildocc::ProcAddress>(OSMesaGetProcAddress(reinterpret_cast<const char*>(name)));
}

extern "C" __attribute__((visibility("default"))) wildocc::ProcAddress glXGetProcAddress(
    const unsigned char* name) {
  return glXGetProcAddressARB(name);
}
