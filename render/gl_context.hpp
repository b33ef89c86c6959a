#pragma once
// An offscreen OpenGL context through OSMesa (software rendering, llvmpipe).

#include <memory>
#include <vector>

namespace quadsim::render {

/// Creates and owns an OSMesa RGBA context with a 24-bit depth buffer and makes it current.
/// MuJoCo renders into its own offscreen framebuffer inside this context; the OSMesa buffer
/// itself only has to exist. Throws std::runtime_error when OSMesa cannot create the context.
class GlContext {
 public:
  GlContext(int width, int height);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  /// Makes this context current on the calling thread.
  void makeCurrent();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadsim::render
