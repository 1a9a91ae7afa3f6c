#include "widgets/offscreen/offscreen_window.h"

// GLEW must come before any other GL header.
#include <GL/glew.h>
#include <vtkCallbackCommand.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkWindowToImageFilter.h>

#include <cstring>

#include "core/common/atomic_file.h"
#include "core/common/error.h"
#include "widgets/offscreen/gl_context.h"

namespace wildocc {

GlBackend parse_gl_backend(const std::string& name) {
  if (name == "egl") return GlBackend::Egl;
  if (name == "osmesa") return GlBackend::OsMesa;
  throw Error("--gl " + name + ": expected egl or osmesa");
}

std::string gl_backend_name(GlBackend backend) {
  return backend == GlBackend::Egl ? "egl" : "osmesa";
}

namespace {
std::unique_ptr<OffscreenGlContext> make_context(GlBackend backend, int width, int height) {
  return backend == GlBackend::Egl ? make_egl_context(width, height) : make_osmesa_context(width, height);
}
}  // namespace

struct OffscreenWindow::Impl {
  std::unique_ptr<OffscreenGlContext> context;  // first: destroyed after the window
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkCallbackCommand> make_current, is_current;

  void start(int width, int height) {
    context->make_current();
    // Debian's GLEW is built for GLX: glewInit() loads every GL entry point VTK
    // calls, then fails for want of a GLX display. VTK logs that failure as an
    // error when it starts the context although rendering works.
    glewInit();
    make_current->SetClientData(this);
    make_current->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
      static_cast<Impl*>(self)->context->make_current();
    });
    window->AddObserver(vtkCommand::WindowMakeCurrentEvent, make_current);
    is_current->SetClientData(this);
    is_current->SetCallback([](vtkObject*, unsigned long, void* self, void* answer) {
      *static_cast<bool*>(answer) = static_cast<Impl*>(self)->context->is_current();
    });
    window->AddObserver(vtkCommand::WindowIsCurrentEvent, is_current);
    window->SetSize(width, height);
    window->SetMultiSamples(0);  // as the studio: MSAA doubles llvmpipe's frame time
    window->SetOwnContext(false);
    window->SetReadyForRendering(true);
    window->SetIsCurrent(true);
  }
};

OffscreenWindow::OffscreenWindow(int width, int height, std::optional<GlBackend> backend)
    : impl_(std::make_unique<Impl>()), width_(width), height_(height) {
  std::string failures;
  for (const GlBackend candidate : kGlBackendOrder) {
    if (backend && candidate != *backend) continue;
    try {
      impl_->context = make_context(candidate, width, height);
      backend_ = candidate;
      break;
    } catch (const Error& e) {
      if (backend) throw;
      failures += (failures.empty() ? "" : "; ") + std::string(e.what());
    }
  }
  if (!impl_->context) throw Error("no offscreen OpenGL context: " + failures);
  impl_->start(width, height);
}

OffscreenWindow::~OffscreenWindow() {
  // The window is released before the context it draws with (Impl's order).
  impl_->window->Finalize();
}

void OffscreenWindow::add_renderer(vtkRenderer* renderer) {
  impl_->window->AddRenderer(renderer);
}

std::vector<uint8_t> OffscreenWindow::render_rgb() {
  impl_->context->make_current();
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

std::string OffscreenWindow::describe_gl() {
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
  for (int y = 0; y < height; ++y)
    std::memcpy(out + static_cast<size_t>(y) * row, &rgb[static_cast<size_t>(height - 1 - y) * row], row);
  write_file_atomically(file, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkPNGWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(image);
    writer->Write();
    if (writer->GetErrorCode() != 0) throw DataError(file, "cannot write PNG");
  });
}

}  // namespace wildocc
