#include "widgets/offscreen/egl_window.h"

// GLEW must come before any other GL header.
#include <GL/glew.h>
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <vtkCallbackCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkLogger.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <cstring>

#include "core/common/atomic_file.h"
#include "core/common/error.h"

namespace wildocc {

struct EglWindow::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLSurface surface = EGL_NO_SURFACE;
  EGLContext context = EGL_NO_CONTEXT;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkCallbackCommand> make_current, is_current;

  void make() const { eglMakeCurrent(display, surface, surface, context); }
};

EglWindow::EglWindow(int width, int height) : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  auto get_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!get_display) throw Error("EGL: eglGetPlatformDisplayEXT is missing (install libegl-mesa0)");
  Impl& d = *impl_;
  d.display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  EGLint major = 0, minor = 0;
  if (d.display == EGL_NO_DISPLAY || !eglInitialize(d.display, &major, &minor))
    throw Error("EGL: cannot open Mesa's surfaceless display");
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8,
                                      EGL_BLUE_SIZE, 8, EGL_ALPHA_SIZE, 8, EGL_DEPTH_SIZE, 24,
                                      EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config;
  EGLint configs = 0;
  if (!eglChooseConfig(d.display, config_attributes, &config, 1, &configs) || configs == 0)
    throw Error("EGL: no RGBA8 + depth pbuffer configuration");
  const EGLint surface_attributes[] = {EGL_WIDTH, width, EGL_HEIGHT, height, EGL_NONE};
  d.surface = eglCreatePbufferSurface(d.display, config, surface_attributes);
  eglBindAPI(EGL_OPENGL_API);
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 2,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  d.context = eglCreateContext(d.display, config, EGL_NO_CONTEXT, context_attributes);
  if (d.surface == EGL_NO_SURFACE || d.context == EGL_NO_CONTEXT) throw Error("EGL: cannot create an OpenGL 3.2 core context");
  d.make();
  // Debian's GLEW is built for GLX: glewInit() loads every GL entry point VTK
  // calls, then fails with "no GLX display". VTK logs that failure as an
  // error when it starts the context although rendering works.
  glewInit();

  d.make_current->SetClientData(impl_.get());
  d.make_current->SetCallback([](vtkObject*, unsigned long, void* self, void*) { static_cast<Impl*>(self)->make(); });
  d.window->AddObserver(vtkCommand::WindowMakeCurrentEvent, d.make_current);
  d.is_current->SetClientData(impl_.get());
  d.is_current->SetCallback([](vtkObject*, unsigned long, void* self, void* answer) {
    *static_cast<bool*>(answer) = eglGetCurrentContext() == static_cast<Impl*>(self)->context;
  });
  d.window->AddObserver(vtkCommand::WindowIsCurrentEvent, d.is_current);
  d.window->SetSize(width, height);
  d.window->SetMultiSamples(0);  // as the studio: MSAA doubles llvmpipe's frame time
  d.window->SetOwnContext(false);
  d.window->SetReadyForRendering(true);
  d.window->SetIsCurrent(true);
}

EglWindow::~EglWindow() {
  Impl& d = *impl_;
  d.window->Finalize();
  eglMakeCurrent(d.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (d.context != EGL_NO_CONTEXT) eglDestroyContext(d.display, d.context);
  if (d.surface != EGL_NO_SURFACE) eglDestroySurface(d.display, d.surface);
  eglTerminate(d.display);
}

void EglWindow::add_renderer(vtkRenderer* renderer) { impl_->window->AddRenderer(renderer); }

std::vector<uint8_t> EglWindow::render_rgb() {
  impl_->make();
  // Each render retries VTK's context start, which logs the expected GLEW
  // error (see the constructor): rendering and read-back run with VTK's
  // stderr log muted.
  const auto verbosity = vtkLogger::GetCurrentVerbosityCutoff();
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  impl_->window->Render();
  vtkNew<vtkWindowToImageFilter> capture;
  capture->SetInput(impl_->window);
  capture->SetInputBufferTypeToRGB();
  capture->ReadFrontBufferOff();
  capture->Update();
  vtkLogger::SetStderrVerbosity(static_cast<vtkLogger::Verbosity>(verbosity));
  const auto* data = static_cast<const uint8_t*>(capture->GetOutput()->GetScalarPointer());
  std::vector<uint8_t> rgb(static_cast<size_t>(width_) * height_ * 3);
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y)  // VTK's rows run bottom-up
    std::memcpy(&rgb[static_cast<size_t>(height_ - 1 - y) * row], data + static_cast<size_t>(y) * row, row);
  return rgb;
}

std::string EglWindow::describe_gl() {
  const auto* version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return std::string(version ? version : "?") + " on " + (renderer ? renderer : "?");
}

void write_png(const std::string& file, const std::vector<uint8_t>& rgb, int width, int height) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(width, height, 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* out = static_cast<uint8_t*>(image->GetScalarPointer());
  const size_t row = static_cast<size_t>(width) * 3;
  for (int y = 0; y < height; ++y) std::memcpy(out + static_cast<size_t>(y) * row, &rgb[static_cast<size_t>(height - 1 - y) * row], row);
  write_file_atomically(file, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(image);
    writer->Write();
    if (writer->GetErrorCode() != 0) throw DataError(file, "cannot write PNG");
  });
}

}  // namespace wildocc
