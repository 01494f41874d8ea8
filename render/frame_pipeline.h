// render/frame_pipeline.h — what happens to a frame after the GL pass, off the
// GL thread: PNG encoding and file writes on a few worker threads, the video
// pipe on its own thread in frame order. A fixed pool of frame buffers is the
// bounded queue: when the consumers fall behind, the GL thread waits for a free
// buffer instead of piling frames up in memory. Every PNG's bytes depend only on
// its pixels and the PNG options, and the video gets the frames in submission
// order, so the files do not depend on thread timing.
#pragma once
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/frame_renderer.h"
#include "render/image.h"
#include "render/png_writer.h"

namespace skyisle::render {

class VideoWriter;

struct FramePipelineOptions {
  std::string frames_dir;          // DIR/frame_%06d.png (number = step); "" = no PNGs
  VideoWriter* video = nullptr;    // fed in order; not owned; nullptr = no video
  PngOptions png = PngOptions::fast();
  int png_threads = 2;             // PNG encoder threads (>= 1 when frames_dir is set)
  int buffers = 0;                 // frame buffers in flight; 0 = png_threads + 3
};

class FramePipeline {
 public:
  explicit FramePipeline(const FramePipelineOptions& options);
  // Stops the workers without waiting for queued frames (an unfinished job).
  ~FramePipeline();
  FramePipeline(const FramePipeline&) = delete;
  FramePipeline& operator=(const FramePipeline&) = delete;

  // A free buffer to draw the next frame into; blocks while every buffer is in
  // use. Rethrows a worker's error (disk full, ffmpeg died) at the first chance.
  Image& acquire();
  // Hands the buffer from the last acquire() to the consumers as frame `step`.
  void submit(int step);
  // Waits until every submitted frame is written; rethrows a worker's error.
  // Does not finish the video (the caller owns it).
  void finish();
  // Seconds in encode / write, summed over the worker threads (valid after finish()).
  const StageTimes& times() const { return times_; }
  int pngs_written() const { return pngs_; }

 private:
  struct Slot {
    Image image;
    int step = 0;
    int pending = 0;  // consumers still reading the image
  };
  void png_worker();
  void video_worker();
  void release(int slot);
  void fail(std::exception_ptr e);
  void rethrow_locked();

  FramePipelineOptions opt_;
  std::vector<Slot> slots_;
  std::mutex m_;
  std::condition_variable free_cv_, png_cv_, video_cv_, done_cv_;
  std::deque<int> free_, png_queue_, video_queue_;
  int acquired_ = -1;
  int in_flight_ = 0;  // slots submitted and not yet released
  bool stop_ = false, closing_ = false;
  std::exception_ptr error_;
  StageTimes times_;
  int pngs_ = 0;
  std::vector<std::thread> threads_;
};

}  // namespace skyisle::render
