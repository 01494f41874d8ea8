// render/frame_renderer.cpp
#include "render/frame_renderer.h"

namespace skyisle::render {

namespace {
GlRenderer* pick(std::unique_ptr<GlRenderer>& owned, GlRenderer* shared) {
  if (shared) return shared;
  owned = std::make_unique<GlRenderer>();
  return owned.get();
}
}  // namespace

FrameRenderer::FrameRenderer(const sim::Scenario& scenario, const Palette& palette, GlRenderer* shared)
    : gl_(pick(owned_, shared)), scene_(scenario, palette, gl_->font()) {}

void FrameRenderer::render(const FrameView& frame, const Camera& camera, Image& out) {
  scene_.build(frame, camera, list_);
  gl_->draw(list_, out);
}

}  // namespace skyisle::render
