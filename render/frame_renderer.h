// render/frame_renderer.h — both stages together for one scenario: the scene
// builder (with its trail history) and a GL renderer (its OSMesa context made
// once and reused for every frame). The GL renderer can be shared between
// several FrameRenderers (tests, benchmarks) to keep a single context.
#pragma once
#include <memory>

#include "render/gl_renderer.h"
#include "render/scene.h"

namespace skyisle::render {

// Seconds spent in each stage of turning frames into files, summed over the
// frames (stages on other threads overlap the GL thread's, so the sum can
// exceed the wall time). `write` is file writes and the video pipe; `finish`
// is waiting for the video encoder to end after the last frame.
struct StageTimes {
  double build = 0, draw = 0, readback = 0, encode = 0, write = 0, finish = 0;
  StageTimes& operator+=(const StageTimes& o) {
    build += o.build, draw += o.draw, readback += o.readback, encode += o.encode, write += o.write,
        finish += o.finish;
    return *this;
  }
};

class FrameRenderer {
 public:
  // `shared` (optional) must outlive this object; otherwise one is created.
  explicit FrameRenderer(const sim::Scenario& scenario, const Palette& palette = default_palette(),
                         GlRenderer* shared = nullptr);
  SceneBuilder& scene() { return scene_; }
  const DrawList& draw_list() const { return list_; }
  // Builds and draws `frame` (does not feed the trail history: call scene().observe).
  void render(const FrameView& frame, const Camera& camera, Image& out);
  // Same, adding the build / draw / readback seconds to `times`.
  void render(const FrameView& frame, const Camera& camera, Image& out, StageTimes& times);

 private:
  std::unique_ptr<GlRenderer> owned_;
  GlRenderer* gl_;
  SceneBuilder scene_;
  DrawList list_;
};

}  // namespace skyisle::render
