// render/osmesa_context.cpp
#include "render/osmesa_context.h"

#include <GL/osmesa.h>

#include <stdexcept>

namespace skyisle::render {

OsmesaContext::OsmesaContext(int width, int height) {
  // Core profile 3.3 as the issue asks; llvmpipe reports 4.5. No depth or
  // stencil: the scene is 2-D and drawn in painter's order.
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                         OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  ctx_ = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx_) throw std::runtime_error("OSMesa: cannot create a GL 3.3 core-profile context");
  resize(width, height);
}

OsmesaContext::~OsmesaContext() {
  if (ctx_) OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void OsmesaContext::resize(int width, int height) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("OSMesa: buffer size must be positive");
  if (width != width_ || height != height_) {
    buffer_.assign(size_t(width) * size_t(height) * 4, 0);
    width_ = width;
    height_ = height;
  }
  make_current();
}

void OsmesaContext::make_current() {
  if (!OSMesaMakeCurrent(static_cast<OSMesaContext>(ctx_), buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("OSMesa: cannot make the context current");
  // Row 0 of our buffer is the top of the image (PNG and video order).
  OSMesaPixelStore(OSMESA_Y_UP, 0);
}

void* OsmesaContext::proc(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

std::string OsmesaContext::describe() const {
  using GetString = const GLubyte* (*)(GLenum);
  auto gs = reinterpret_cast<GetString>(proc("glGetString"));
  if (!gs) return "unknown";
  return std::string(reinterpret_cast<const char*>(gs(GL_VERSION))) + " / " +
         reinterpret_cast<const char*>(gs(GL_RENDERER));
}

}  // namespace skyisle::render
