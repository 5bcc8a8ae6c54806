#include "renders/gl_context.h"

#include <GL/osmesa.h>
// osmesa.h brings GL/gl.h; the framebuffer object entry points (OpenGL 3.0) are loaded at run
// time with OSMesaGetProcAddress, so their pointer types come from glext.h.
#include <GL/glext.h>

#include <cstring>
#include <stdexcept>
#include <vector>

// Mesa keeps a few hundred bytes per OSMesa buffer until exit; LeakSanitizer (the ASan build's
// tests) must not report that as our leak. The sanitizer runtime looks this hook up by name.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace lama::render {

namespace {

template <typename F>
F Load(const char* name) {
  auto f = reinterpret_cast<F>(OSMesaGetProcAddress(name));
  if (f == nullptr) throw std::runtime_error(std::string("OpenGL function missing: ") + name);
  return f;
}

}  // namespace

struct GlContext::Impl {
  int width = 0;
  int height = 0;
  int samples = 0;
  OSMesaContext ctx = nullptr;
  std::vector<unsigned char> buffer;  // the OSMesa color buffer, rows bottom to top
  GLuint fbo = 0;
  GLuint renderbuffers[2] = {0, 0};
  PFNGLBINDFRAMEBUFFERPROC BindFramebuffer = nullptr;
  PFNGLBLITFRAMEBUFFERPROC BlitFramebuffer = nullptr;

  void Destroy() {
    if (ctx == nullptr) return;
    MakeCurrent();
    if (fbo != 0) {
      BindFramebuffer(GL_FRAMEBUFFER, 0);
      Load<PFNGLDELETEFRAMEBUFFERSPROC>("glDeleteFramebuffers")(1, &fbo);
      Load<PFNGLDELETERENDERBUFFERSPROC>("glDeleteRenderbuffers")(2, renderbuffers);
    }
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(ctx);
    ctx = nullptr;
  }

  void MakeCurrent() {
    if (OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, width, height) == 0) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
  }
};

GlContext::GlContext(int width, int height, int samples) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  m.samples = samples > 1 ? samples : 0;
  // A compatibility profile: the renderer uses OpenGL 1.x drawing (display lists, fixed-function
  // lighting, clip planes, stencil) plus framebuffer objects for multisampling.
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_PROFILE,
                         OSMESA_COMPAT_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         0,
                         0};
  m.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (m.ctx == nullptr) throw std::runtime_error("OSMesa: cannot create an OpenGL 3.0 context");
  m.buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
  try {
    m.MakeCurrent();
    if (m.samples > 0) CreateMultisampleBuffers();
  } catch (...) {
    m.Destroy();
    throw;
  }
}

void GlContext::CreateMultisampleBuffers() {
  Impl& m = *impl_;
  const int width = m.width, height = m.height;

  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (m.samples > max_samples) {
    throw std::runtime_error("OpenGL offers at most " + std::to_string(max_samples) +
                             " samples for anti-aliasing, " + std::to_string(m.samples) +
                             " requested");
  }
  auto GenFramebuffers = Load<PFNGLGENFRAMEBUFFERSPROC>("glGenFramebuffers");
  auto GenRenderbuffers = Load<PFNGLGENRENDERBUFFERSPROC>("glGenRenderbuffers");
  auto BindRenderbuffer = Load<PFNGLBINDRENDERBUFFERPROC>("glBindRenderbuffer");
  auto Storage = Load<PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC>("glRenderbufferStorageMultisample");
  auto Attach = Load<PFNGLFRAMEBUFFERRENDERBUFFERPROC>("glFramebufferRenderbuffer");
  auto Status = Load<PFNGLCHECKFRAMEBUFFERSTATUSPROC>("glCheckFramebufferStatus");
  m.BindFramebuffer = Load<PFNGLBINDFRAMEBUFFERPROC>("glBindFramebuffer");
  m.BlitFramebuffer = Load<PFNGLBLITFRAMEBUFFERPROC>("glBlitFramebuffer");
  GenFramebuffers(1, &m.fbo);
  m.BindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  GenRenderbuffers(2, m.renderbuffers);
  BindRenderbuffer(GL_RENDERBUFFER, m.renderbuffers[0]);
  Storage(GL_RENDERBUFFER, m.samples, GL_RGBA8, width, height);
  BindRenderbuffer(GL_RENDERBUFFER, m.renderbuffers[1]);
  Storage(GL_RENDERBUFFER, m.samples, GL_DEPTH24_STENCIL8, width, height);
  Attach(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.renderbuffers[0]);
  Attach(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, m.renderbuffers[1]);
  if (Status(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("OpenGL: the multisample framebuffer is incomplete");
  }
}

GlContext::~GlContext() { impl_->Destroy(); }

int GlContext::width() const { return impl_->width; }
int GlContext::height() const { return impl_->height; }
int GlContext::samples() const { return impl_->samples; }

std::string GlContext::renderer() const {
  impl_->MakeCurrent();
  const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  return s != nullptr ? s : "";
}

void GlContext::BeginFrame() {
  impl_->MakeCurrent();
  if (impl_->fbo != 0) impl_->BindFramebuffer(GL_FRAMEBUFFER, impl_->fbo);
}

Image GlContext::EndFrame() {
  Impl& m = *impl_;
  if (m.fbo != 0) {
    m.BindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
    m.BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    m.BlitFramebuffer(0, 0, m.width, m.height, 0, 0, m.width, m.height, GL_COLOR_BUFFER_BIT,
                      GL_NEAREST);
  }
  glFinish();
  Image image(m.width, m.height);
  const std::size_t row = static_cast<std::size_t>(m.width) * 4;
  for (int y = 0; y < m.height; ++y) {
    std::memcpy(image.rgba.data() + static_cast<std::size_t>(y) * row,
                m.buffer.data() + static_cast<std::size_t>(m.height - 1 - y) * row, row);
  }
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) image.rgba[i] = 255;
  return image;
}

}  // namespace lama::render
