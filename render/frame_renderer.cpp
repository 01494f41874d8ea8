// render/frame_renderer.cpp
#include "render/frame_renderer.h"

#include <chrono>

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

void FrameRenderer::render(const FrameView& frame, const Camera& camera, Image& out, StageTimes& times) {
  using clock = std::chrono::steady_clock;
  auto t0 = clock::now();
  scene_.build(frame, camera, list_);
  auto t1 = clock::now();
  gl_->draw_only(list_);
  auto t2 = clock::now();
  gl_->read_into(out);
  auto t3 = clock::now();
  times.build += std::chrono::duration<double>(t1 - t0).count();
  times.draw += std::chrono::duration<double>(t2 - t1).count();
  times.readback += std::chrono::duration<double>(t3 - t2).count();
}

}  // namespace skyisle::render
