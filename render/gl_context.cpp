#include "render/gl_context.hpp"

#include <GL/osmesa.h>

#include <stdexcept>

namespace quadsim::render {

struct GlContext::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  int width = 0, height = 0;
};

GlContext::GlContext(int width, int height) : impl_(std::make_unique<Impl>()) {
  impl_->width = width;
  impl_->height = height;
  impl_->buffer.resize(static_cast<size_t>(width) * height * 4);
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!impl_->context) throw std::runtime_error("OSMesa: cannot create an offscreen GL context");
  makeCurrent();
}

GlContext::~GlContext() {
  if (impl_->context) OSMesaDestroyContext(impl_->context);
}

void GlContext::makeCurrent() {
  if (!OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, impl_->width,
                         impl_->height))
    throw std::runtime_error("OSMesa: cannot make the GL context current");
}

}  // namespace quadsim::render
