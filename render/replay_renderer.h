// render/replay_renderer.h — recorded battle -> PNG frames and/or a video
// (`skyisle render REPLAY`, `skyisle simulate ... --render DIR`).
#pragma once
#include <functional>
#include <optional>
#include <string>

#include "render/camera.h"
#include "render/frame_renderer.h"
#include "render/image.h"
#include "render/palette.h"
#include "render/png_writer.h"
#include "render/video_writer.h"
#include "sim/recording/recording.h"

namespace skyisle::render {

struct RenderOptions {
  int width = 1280, height = 720;
  int every = 1;                 // draw every K-th frame, and the last (trails still follow every frame)
  int from = 0;                  // first frame index (0 = initial state)
  int to = -1;                   // last frame index, inclusive; -1 = last frame
  std::optional<Region> zoom;    // map region; default: the whole map
  bool labels = false;           // unit labels ("F3", "R1") beside the glyphs
  std::string frames_dir;        // DIR/frame_000123.png (number = step); "" = no PNGs
  std::string video_path;        // .mp4 or .gif; "" = no video
  double fps = 30;
  std::optional<Palette> palette;  // default: the embedded palette
  // Threads that encode and write PNGs while the GL thread draws the next
  // frames (the video pipe always gets a thread of its own then); -1: one per
  // core (at most 4); 0: everything on the GL thread, one frame after another.
  int encode_threads = -1;
  PngOptions png = PngOptions::fast();
  std::string x264_preset = kFastX264Preset;  // .mp4 only
  // .mp4 of even size: convert frames to yuv420p before the pipe (VideoWriter);
  // false pipes RGBA and lets ffmpeg convert (the first render path, for
  // `bench render --baseline`).
  bool video_yuv = true;
};

struct RenderReport {
  int frames = 0;                // frames drawn
  int pngs = 0;
  int video_frames = 0;
  double seconds = 0;            // wall time of the whole job
  std::string gl;                // GL version / renderer used
  StageTimes stages;             // seconds per stage, summed over frames
};

// done, total (frames to draw)
using RenderProgress = std::function<void(int, int)>;

// Validates the options against the replay (bad range, folder not writable,
// ffmpeg absent when a video is asked for) before drawing anything; throws
// std::runtime_error with a message naming the option or path.
RenderReport render_replay_to_frames(const sim::Recording& replay, const RenderOptions& options,
                                     const RenderProgress& progress = {});

// Creates `dir` if needed and checks it is writable; throws naming the folder.
void ensure_output_dir(const std::string& dir);

// One frame of a replay as `render` draws it: trails from the preceding frames,
// the rewards summed up to it, the outcome on the last frame.
Image render_replay_frame(const sim::Recording& replay, int index, int width, int height,
                          const std::optional<Region>& zoom = std::nullopt,
                          const Palette& palette = default_palette(), bool labels = false);

// The scenario's initial state (Arena::reset(seed)) drawn at width x height.
Image render_initial_state(const sim::Scenario& scenario, uint64_t seed, int width, int height,
                           const std::optional<Region>& zoom = std::nullopt,
                           const Palette& palette = default_palette());

}  // namespace skyisle::render
