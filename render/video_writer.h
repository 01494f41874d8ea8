// render/video_writer.h — video by piping raw RGBA frames to the `ffmpeg` binary
// (an optional runtime dependency). `.mp4` is H.264 (libx264, yuv420p,
// padded to even dimensions); `.gif` uses palettegen/paletteuse. ffmpeg writes
// OUT.part and the file is renamed on a clean finish, so a failure never leaves
// a half-written video.
#pragma once
#include <string>
#include <sys/types.h>

#include "render/image.h"

namespace skyisle::render {

// x264's speed/size presets (ultrafast .. veryslow): faster presets give larger
// files at the same quality (-crf 20). `render` uses kFastX264Preset.
inline constexpr const char* kFastX264Preset = "superfast";

// Full path of an executable found on PATH, or "" when absent.
std::string find_on_path(const std::string& program);

class VideoWriter {
 public:
  // Throws std::runtime_error when ffmpeg is not on PATH ("ffmpeg not found on
  // PATH: install ffmpeg to write OUT.mp4"), the extension is neither .mp4 nor
  // .gif, or ffmpeg cannot be started.
  VideoWriter(const std::string& path, int width, int height, double fps,
              const std::string& x264_preset = kFastX264Preset);
  ~VideoWriter();  // abandons an unfinished video (kills ffmpeg, removes OUT.part)
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Frames must be width x height. Throws when ffmpeg has died (with its log).
  void add_frame(const Image& frame);
  // Closes the pipe, waits for ffmpeg, renames OUT.part to OUT. Throws on failure.
  void finish();
  int frames() const { return frames_; }

 private:
  std::string path_, part_, log_;
  int width_, height_;
  int frames_ = 0;
  int fd_ = -1;
  pid_t pid_ = -1;
  std::string ffmpeg_log_tail() const;
  void abandon();
};

}  // namespace skyisle::render
