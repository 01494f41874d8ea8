// render/frame_pipeline.cpp
#include "render/frame_pipeline.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "render/video_writer.h"

namespace skyisle::render {

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

FramePipeline::FramePipeline(const FramePipelineOptions& options) : opt_(options) {
  const bool pngs = !opt_.frames_dir.empty();
  if (!pngs && !opt_.video) throw std::invalid_argument("FramePipeline: neither a frames folder nor a video");
  if (pngs && opt_.png_threads < 1) throw std::invalid_argument("FramePipeline: png_threads must be >= 1");
  int n = opt_.buffers > 0 ? opt_.buffers : (pngs ? opt_.png_threads : 0) + 3;
  slots_.resize(size_t(n));
  for (int i = 0; i < n; ++i) free_.push_back(i);
  if (pngs)
    for (int t = 0; t < opt_.png_threads; ++t) threads_.emplace_back([this] { png_worker(); });
  if (opt_.video) threads_.emplace_back([this] { video_worker(); });
}

FramePipeline::~FramePipeline() {
  {
    std::lock_guard<std::mutex> lk(m_);
    stop_ = true;
  }
  png_cv_.notify_all();
  video_cv_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
}

void FramePipeline::rethrow_locked() {
  if (error_) std::rethrow_exception(error_);
}

void FramePipeline::fail(std::exception_ptr e) {
  {
    std::lock_guard<std::mutex> lk(m_);
    if (!error_) error_ = e;
  }
  free_cv_.notify_all();
  done_cv_.notify_all();
  png_cv_.notify_all();
  video_cv_.notify_all();
}

Image& FramePipeline::acquire() {
  std::unique_lock<std::mutex> lk(m_);
  if (acquired_ >= 0) throw std::logic_error("FramePipeline::acquire: previous frame not submitted");
  free_cv_.wait(lk, [this] { return !free_.empty() || error_; });
  rethrow_locked();
  acquired_ = free_.front();
  free_.pop_front();
  return slots_[size_t(acquired_)].image;
}

void FramePipeline::submit(int step) {
  {
    std::lock_guard<std::mutex> lk(m_);
    rethrow_locked();
    if (acquired_ < 0) throw std::logic_error("FramePipeline::submit: no frame acquired");
    Slot& s = slots_[size_t(acquired_)];
    s.step = step;
    s.pending = (opt_.frames_dir.empty() ? 0 : 1) + (opt_.video ? 1 : 0);
    ++in_flight_;
    if (!opt_.frames_dir.empty()) png_queue_.push_back(acquired_);
    if (opt_.video) video_queue_.push_back(acquired_);
    acquired_ = -1;
  }
  png_cv_.notify_one();
  video_cv_.notify_one();
}

void FramePipeline::release(int slot) {
  Slot& s = slots_[size_t(slot)];
  if (--s.pending == 0) {
    free_.push_back(slot);
    --in_flight_;
    free_cv_.notify_one();
    if (in_flight_ == 0) done_cv_.notify_all();
  }
}

void FramePipeline::finish() {
  std::unique_lock<std::mutex> lk(m_);
  done_cv_.wait(lk, [this] { return in_flight_ == 0 || error_; });
  rethrow_locked();
  stop_ = true;
  lk.unlock();
  png_cv_.notify_all();
  video_cv_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void FramePipeline::png_worker() {
  std::vector<unsigned char> bytes;  // reused: no allocation once warm
  char name[32];
  for (;;) {
    int slot;
    {
      std::unique_lock<std::mutex> lk(m_);
      png_cv_.wait(lk, [this] { return stop_ || error_ || !png_queue_.empty(); });
      if (stop_ || error_) return;
      slot = png_queue_.front();
      png_queue_.pop_front();
    }
    try {
      const Slot& s = slots_[size_t(slot)];
      auto t0 = std::chrono::steady_clock::now();
      encode_png_into(s.image, bytes, opt_.png);
      const double encode = since(t0);
      std::snprintf(name, sizeof name, "/frame_%06d.png", s.step);
      auto t1 = std::chrono::steady_clock::now();
      write_png_file(opt_.frames_dir + name, bytes);
      const double write = since(t1);
      std::lock_guard<std::mutex> lk(m_);
      times_.encode += encode;
      times_.write += write;
      ++pngs_;
      release(slot);
    } catch (...) {
      fail(std::current_exception());
      return;
    }
  }
}

void FramePipeline::video_worker() {
  for (;;) {
    int slot;
    {
      std::unique_lock<std::mutex> lk(m_);
      video_cv_.wait(lk, [this] { return stop_ || error_ || !video_queue_.empty(); });
      if (stop_ || error_) return;
      slot = video_queue_.front();
      video_queue_.pop_front();
    }
    try {
      auto t0 = std::chrono::steady_clock::now();
      opt_.video->add_frame(slots_[size_t(slot)].image);
      const double write = since(t0);
      std::lock_guard<std::mutex> lk(m_);
      times_.write += write;
      release(slot);
    } catch (...) {
      fail(std::current_exception());
      return;
    }
  }
}

}  // namespace skyisle::render
