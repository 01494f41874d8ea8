// render/replay_renderer.cpp
#include "render/replay_renderer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <thread>

#include "render/frame_pipeline.h"
#include "render/frame_renderer.h"
#include "render/frame_selection.h"
#include "render/png_writer.h"
#include "render/video_writer.h"
#include "sim/world/arena.h"

namespace skyisle::render {

namespace {
// View of frame i; adds the rewards received arriving at it (sim/recording/recording.h) to the
// running per-side score. Frames must be visited in order from 0.
FrameView replay_view(const sim::Recording& replay, int i, double score[2]) {
  const sim::RecordingFrame& f = replay.frames[size_t(i)];
  for (size_t u = 0; u < f.rewards.size() && u < f.uavs.size(); ++u) score[f.uavs[u].team & 1] += f.rewards[u];
  FrameView v = view_of(f, replay.header.team_size, score);
  if (i == int(replay.frames.size()) - 1 && (replay.terminated || replay.truncated)) {
    v.done = true;
    v.winner = replay.metrics[0].outcome == sim::Outcome::Win   ? 0
               : replay.metrics[1].outcome == sim::Outcome::Win ? 1
                                                                : -1;
    v.end_reason = replay.metrics[0].end_reason;
  }
  return v;
}
}  // namespace

void ensure_output_dir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir + ": cannot create output folder: " + ec.message());
  if (!fs::is_directory(dir, ec)) throw std::runtime_error(dir + ": output path is not a folder");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) throw std::runtime_error(dir + ": output folder is not writable");
}

RenderReport render_replay_to_frames(const sim::Recording& replay, const RenderOptions& opt,
                                     const RenderProgress& progress) {
  auto t0 = std::chrono::steady_clock::now();
  const int n = int(replay.frames.size());
  if (n == 0) throw std::runtime_error("replay has no frames");
  if (opt.every < 1) throw std::runtime_error("--every: must be >= 1, got " + std::to_string(opt.every));
  int last = opt.to < 0 ? n - 1 : opt.to;
  if (opt.from < 0 || opt.from >= n)
    throw std::runtime_error("--from: frame " + std::to_string(opt.from) + " outside 0.." + std::to_string(n - 1));
  if (last >= n) last = n - 1;
  if (last < opt.from)
    throw std::runtime_error("--to: " + std::to_string(opt.to) + " is before --from " + std::to_string(opt.from));
  if (opt.frames_dir.empty() && opt.video_path.empty())
    throw std::runtime_error("nothing to write: give a frames folder and/or a video path");
  // Fail on a missing ffmpeg before creating any folder.
  if (!opt.video_path.empty() && find_on_path("ffmpeg").empty())
    throw std::runtime_error("ffmpeg not found on PATH: install ffmpeg to write " + opt.video_path);
  if (!opt.frames_dir.empty()) ensure_output_dir(opt.frames_dir);
  if (!opt.video_path.empty()) {
    std::filesystem::path parent = std::filesystem::path(opt.video_path).parent_path();
    ensure_output_dir(parent.empty() ? "." : parent.string());
  }

  FrameRenderer fr(replay.header.scenario, opt.palette ? *opt.palette : default_palette());
  SceneBuilder& scene = fr.scene();
  scene.set_labels(opt.labels);
  Camera cam = opt.zoom ? scene.region_camera(*opt.zoom, opt.width, opt.height)
                        : scene.default_camera(opt.width, opt.height);
  std::unique_ptr<VideoWriter> video;
  if (!opt.video_path.empty())
    video = std::make_unique<VideoWriter>(opt.video_path, opt.width, opt.height, opt.fps, opt.x264_preset,
                                          opt.video_yuv);

  RenderReport rep;
  rep.gl = "OSMesa";
  const FrameSelection selection{opt.from, last, opt.every};
  const int total = selection.count();
  int threads = opt.encode_threads;
  if (threads < 0) threads = std::clamp(int(std::thread::hardware_concurrency()), 1, 4);
  std::unique_ptr<FramePipeline> pipeline;
  if (threads > 0) {
    FramePipelineOptions po;
    po.frames_dir = opt.frames_dir;
    po.video = video.get();
    po.png = opt.png;
    po.png_threads = threads;
    pipeline = std::make_unique<FramePipeline>(po);
  }
  double score[2] = {0, 0};
  Image serial_img;
  std::vector<unsigned char> png;
  char name[64];
  using clock = std::chrono::steady_clock;
  auto seconds_since = [](clock::time_point t) { return std::chrono::duration<double>(clock::now() - t).count(); };
  for (int i = 0; i <= last; ++i) {
    const sim::RecordingFrame& f = replay.frames[size_t(i)];
    FrameView v = replay_view(replay, i, score);
    scene.observe(v);  // every frame from 0: the HUD's reward sums follow them (render/reward_tally.h)
    if (!selection.contains(i)) continue;
    ++rep.frames;
    if (pipeline) {
      fr.render(v, cam, pipeline->acquire(), rep.stages);
      pipeline->submit(f.step);
    } else {
      fr.render(v, cam, serial_img, rep.stages);
      if (!opt.frames_dir.empty()) {
        std::snprintf(name, sizeof name, "/frame_%06d.png", f.step);
        auto t1 = clock::now();
        encode_png_into(serial_img, png, opt.png);
        rep.stages.encode += seconds_since(t1);
        auto t2 = clock::now();
        write_png_file(opt.frames_dir + name, png);
        rep.stages.write += seconds_since(t2);
        ++rep.pngs;
      }
      if (video) {
        auto t1 = clock::now();
        video->add_frame(serial_img);
        rep.stages.write += seconds_since(t1);
      }
    }
    if (progress) progress(rep.frames, total);
  }
  if (pipeline) {
    pipeline->finish();
    rep.stages += pipeline->times();
    rep.pngs = pipeline->pngs_written();
  }
  if (video) {
    auto t1 = clock::now();
    video->finish();
    rep.stages.finish += seconds_since(t1);
    rep.video_frames = video->frames();
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

Image render_replay_frame(const sim::Recording& replay, int index, int width, int height,
                          const std::optional<Region>& zoom, const Palette& palette, bool labels) {
  if (index < 0 || index >= int(replay.frames.size()))
    throw std::runtime_error("frame " + std::to_string(index) + " outside the replay's 0.." +
                             std::to_string(int(replay.frames.size()) - 1));
  FrameRenderer fr(replay.header.scenario, palette);
  Camera cam = zoom ? fr.scene().region_camera(*zoom, width, height) : fr.scene().default_camera(width, height);
  fr.scene().set_labels(labels);
  double score[2] = {0, 0};
  Image img;
  for (int i = 0; i <= index; ++i) {
    FrameView v = replay_view(replay, i, score);
    fr.scene().observe(v);
    if (i == index) fr.render(v, cam, img);
  }
  return img;
}

Image render_initial_state(const sim::Scenario& scenario, uint64_t seed, int width, int height,
                           const std::optional<Region>& zoom, const Palette& palette) {
  sim::Arena arena(scenario);
  arena.reset(seed);
  FrameRenderer fr(scenario, palette);
  Camera cam = zoom ? fr.scene().region_camera(*zoom, width, height) : fr.scene().default_camera(width, height);
  FrameView v = view_of(arena.state());
  fr.scene().observe(v);  // step 0: the HUD's reward sums start here
  Image img;
  fr.render(v, cam, img);
  return img;
}

}  // namespace skyisle::render
