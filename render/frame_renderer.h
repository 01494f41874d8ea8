// render/frame_renderer.h — both stages together for one scenario: the scene
// builder (with its trail history) and a GL renderer (its OSMesa context made
// once and reused for every frame). The GL renderer can be shared between
// several FrameRenderers (tests, benchmarks) to keep a single context.
#pragma once
#include <memory>

#include "render/gl_renderer.h"
#include "render/scene.h"

namespace skyisle::render {

class FrameRenderer {
 public:
  // `shared` (optional) must outlive this object; otherwise one is created.
  explicit FrameRenderer(const sim::Scenario& scenario, const Palette& palette = default_palette(),
                         GlRenderer* shared = nullptr);
  SceneBuilder& scene() { return scene_; }
  const DrawList& draw_list() const { return list_; }
  // Builds and draws `frame` (does not feed the trail history: call scene().observe).
  void render(const FrameView& frame, const Camera& camera, Image& out);

 private:
  std::unique_ptr<GlRenderer> owned_;
  GlRenderer* gl_;
  SceneBuilder scene_;
  DrawList list_;
};

}  // namespace skyisle::render
