// render/video_writer.cpp — posix_spawn instead of popen so paths need no shell
// quoting; SIGPIPE is blocked around writes (thread-local mask) so a dying ffmpeg
// becomes an error message, not a killed process.
#include "render/video_writer.h"

#include <algorithm>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace skyisle::render {

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::stringstream ss(path);
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    // An empty PATH entry means the current directory.
    std::string full = (dir.empty() ? std::string(".") : dir) + "/" + program;
    struct stat st;
    if (::stat(full.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(full.c_str(), X_OK) == 0) return full;
  }
  return "";
}

namespace {
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

VideoWriter::VideoWriter(const std::string& path, int width, int height, double fps,
                         const std::string& x264_preset, bool convert_yuv)
    : path_(path), part_(path + ".part"), log_(path + ".ffmpeg.log"), width_(width), height_(height) {
  bool mp4 = ends_with(path, ".mp4"), gif = ends_with(path, ".gif");
  if (!mp4 && !gif) throw std::runtime_error(path + ": video must end in .mp4 or .gif");
  if (width <= 0 || height <= 0) throw std::runtime_error(path + ": video frame size must be positive");
  if (!(fps > 0 && fps <= 240)) throw std::runtime_error(path + ": fps must be in (0, 240]");
  std::string ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty()) throw std::runtime_error("ffmpeg not found on PATH: install ffmpeg to write " + path);

  char size[32], rate[32];
  std::snprintf(size, sizeof size, "%dx%d", width, height);
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::vector<std::string> args = {ffmpeg, "-hide_banner", "-loglevel", "error", "-nostdin", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgba", "-s", size, "-r", rate,
                                   "-i", "pipe:0"};
  yuv_ = convert_yuv && mp4 && width % 2 == 0 && height % 2 == 0;
  if (yuv_) {
    args[size_t(std::find(args.begin(), args.end(), std::string("rgba")) - args.begin())] = "yuv420p";
    yuv_buf_.resize(size_t(width) * size_t(height) * 3 / 2);
  }
  if (mp4) {
    // yuv420p needs even dimensions: pad by one pixel when odd (only then: the
    // filter costs a frame copy).
    if (width % 2 || height % 2) args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"});
    args.insert(args.end(), {"-c:v", "libx264", "-preset", x264_preset, "-crf", "20", "-pix_fmt", "yuv420p",
                             "-movflags", "+faststart", "-f", "mp4", part_});
  } else {
    args.insert(args.end(), {"-vf", "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse=dither=bayer",
                             "-f", "gif", part_});
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(path + ": cannot create a pipe to ffmpeg: " + std::strerror(errno));
  ::fcntl(fds[1], F_SETFD, FD_CLOEXEC);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[0], 0);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  int rc = posix_spawn(&pid_, ffmpeg.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    throw std::runtime_error(path + ": cannot start ffmpeg: " + std::strerror(rc));
  }
  fd_ = fds[1];
}

VideoWriter::~VideoWriter() { abandon(); }

void VideoWriter::abandon() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    int status;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    std::remove(part_.c_str());
    std::remove(log_.c_str());
  }
}

std::string VideoWriter::ffmpeg_log_tail() const {
  std::ifstream in(log_);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (all.size() > 600) all = std::string("...").append(all, all.size() - 600, 600);
  while (!all.empty() && (all.back() == '\n' || all.back() == '\r')) all.pop_back();
  return all.empty() ? "(no output)" : all;
}

void VideoWriter::rgba_to_yuv420p(const Image& frame, uint8_t* out) {
  const int W = frame.width, H = frame.height;
  uint8_t* Y = out;
  uint8_t* U = out + size_t(W) * size_t(H);
  uint8_t* V = U + size_t(W / 2) * size_t(H / 2);
  for (int y = 0; y < H; y += 2) {
    const uint8_t* r0 = frame.rgba.data() + size_t(y) * size_t(W) * 4;
    const uint8_t* r1 = r0 + size_t(W) * 4;
    uint8_t* y0 = Y + size_t(y) * size_t(W);
    uint8_t* y1 = y0 + W;
    uint8_t* u = U + size_t(y / 2) * size_t(W / 2);
    uint8_t* v = V + size_t(y / 2) * size_t(W / 2);
    for (int x = 0; x < W; ++x) {
      y0[x] = uint8_t(((66 * r0[4 * x] + 129 * r0[4 * x + 1] + 25 * r0[4 * x + 2] + 128) >> 8) + 16);
      y1[x] = uint8_t(((66 * r1[4 * x] + 129 * r1[4 * x + 1] + 25 * r1[4 * x + 2] + 128) >> 8) + 16);
    }
    for (int x = 0; x < W / 2; ++x) {
      const uint8_t* a = r0 + 8 * x;
      const uint8_t* b = r1 + 8 * x;
      const int R = a[0] + a[4] + b[0] + b[4], G = a[1] + a[5] + b[1] + b[5], B = a[2] + a[6] + b[2] + b[6];
      // Sums of four pixels: the coefficients' >> 8 becomes >> 10 (rounded).
      u[x] = uint8_t(((-38 * R - 74 * G + 112 * B + 512) >> 10) + 128);
      v[x] = uint8_t(((112 * R - 94 * G - 18 * B + 512) >> 10) + 128);
    }
  }
}

void VideoWriter::add_frame(const Image& frame) {
  if (fd_ < 0) throw std::runtime_error(path_ + ": video already finished");
  if (frame.width != width_ || frame.height != height_)
    throw std::runtime_error(path_ + ": frame size differs from the video size");
  if (yuv_) rgba_to_yuv420p(frame, yuv_buf_.data());
  sigset_t block, old;
  sigemptyset(&block);
  sigaddset(&block, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &block, &old);
  const uint8_t* p = yuv_ ? yuv_buf_.data() : frame.rgba.data();
  size_t left = yuv_ ? yuv_buf_.size() : frame.rgba.size();
  int err = 0;
  while (left > 0) {
    ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    p += n;
    left -= size_t(n);
  }
  if (err == EPIPE) {  // swallow the pending SIGPIPE before unblocking
    struct timespec zero = {0, 0};
    sigtimedwait(&block, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  if (err != 0) {
    // Collect ffmpeg's exit and message before cleaning up.
    ::close(fd_);
    fd_ = -1;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    std::string tail = ffmpeg_log_tail();
    std::remove(part_.c_str());
    std::remove(log_.c_str());
    throw std::runtime_error(path_ + ": ffmpeg stopped accepting frames: " + tail);
  }
  ++frames_;
}

void VideoWriter::finish() {
  if (fd_ < 0) throw std::runtime_error(path_ + ": video already finished");
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  pid_ = -1;
  bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ok) {
    std::string tail = ffmpeg_log_tail();
    std::remove(part_.c_str());
    std::remove(log_.c_str());
    throw std::runtime_error(path_ + ": ffmpeg failed: " + tail);
  }
  std::remove(log_.c_str());
  if (std::rename(part_.c_str(), path_.c_str()) != 0) {
    int e = errno;
    std::remove(part_.c_str());
    throw std::runtime_error(path_ + ": cannot rename the video into place: " + std::strerror(e));
  }
}

}  // namespace skyisle::render
