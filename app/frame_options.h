// app/frame_options.h — the options every command that renders a replay reads
// the same way (render, bench render --replay): frame size, stride, frame rate.
#pragma once
#include "render/replay_renderer.h"

namespace skyisle::app {

inline render::RenderOptions frame_options(int width, int height, int every, double fps) {
  render::RenderOptions ro;
  ro.width = width;
  ro.height = height;
  ro.every = every;
  ro.fps = fps;
  return ro;
}

}  // namespace skyisle::app
