// render/video_writer.h — video by piping raw frames to the `ffmpeg` binary
// (an optional runtime dependency). `.mp4` is H.264 (libx264, yuv420p): frames
// of even size are converted to yuv420p here (BT.601, limited range, the
// conversion ffmpeg's swscale applies by default) so the pipe carries 1.5 bytes a
// pixel instead of 4 and ffmpeg skips its own conversion; odd sizes go as RGBA
// and are padded to even dimensions by ffmpeg. `.gif` uses palettegen/paletteuse. ffmpeg writes
// OUT.part and the file is renamed on a clean finish, so a failure never leaves
// a half-written video.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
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
  // convert_yuv = false pipes RGBA even for an even-sized .mp4 (ffmpeg converts).
  VideoWriter(const std::string& path, int width, int height, double fps,
              const std::string& x264_preset = kFastX264Preset, bool convert_yuv = true);
  ~VideoWriter();  // abandons an unfinished video (kills ffmpeg, removes OUT.part)
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // RGBA -> planar yuv420p (Y plane, then U and V at half resolution), BT.601
  // limited range with 2x2 averaged chroma; width and height must be even.
  static void rgba_to_yuv420p(const Image& frame, uint8_t* out);

  // Frames must be width x height. Throws when ffmpeg has died (with its log).
  void add_frame(const Image& frame);
  // Closes the pipe, waits for ffmpeg, renames OUT.part to OUT. Throws on failure.
  void finish();
  int frames() const { return frames_; }

 private:
  std::string path_, part_, log_;
  int width_, height_;
  int frames_ = 0;
  bool yuv_ = false;               // frames are converted to yuv420p before the pipe
  std::vector<uint8_t> yuv_buf_;   // one converted frame, sized once
  int fd_ = -1;
  pid_t pid_ = -1;
  std::string ffmpeg_log_tail() const;
  void abandon();
};

}  // namespace skyisle::render
