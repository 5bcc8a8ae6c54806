#pragma once
// An offscreen OpenGL context (OSMesa: Mesa's software rasterizer llvmpipe, no X server, no GPU)
// with a color, depth and stencil buffer of a fixed size, optionally multisampled. The only place
// that talks to OSMesa.

#include <memory>
#include <string>

#include "renders/image.h"

namespace lama::render {

class GlContext {
 public:
  // `samples`: 0 or 1 for no anti-aliasing, else the multisample count (2, 4, ...). Throws
  // std::runtime_error when OSMesa cannot create the context or offers fewer samples.
  GlContext(int width, int height, int samples);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  int width() const;
  int height() const;
  int samples() const;
  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"

  // Makes the context current on this thread and binds the framebuffer to draw into.
  void BeginFrame();
  // Resolves the multisampled buffer, waits for OpenGL to finish and returns the picture.
  Image EndFrame();

 private:
  void CreateMultisampleBuffers();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lama::render
