// render/osmesa_context.h — owns one OSMesa core-profile GL 3.3+ context (off-screen,
// no display, no GPU; llvmpipe). Created once and reused; resize()
// re-binds a new colour buffer of any size. The buffer is top row first.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace skyisle::render {

class OsmesaContext {
 public:
  // Throws std::runtime_error when OSMesa cannot create a 3.3 core context.
  OsmesaContext(int width, int height);
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  // Makes the context current on a width x height buffer (reallocates only on change).
  void resize(int width, int height);
  void make_current();
  int width() const { return width_; }
  int height() const { return height_; }
  // RGBA8 rows, top first; valid after glFinish().
  const uint8_t* pixels() const { return buffer_.data(); }
  // "4.5 (Core Profile) Mesa 22.3.6 / llvmpipe ..."
  std::string describe() const;
  // Resolves a GL entry point through OSMesa (never through glvnd's libOpenGL).
  static void* proc(const char* name);

 private:
  void* ctx_ = nullptr;  // OSMesaContext
  int width_ = 0, height_ = 0;
  std::vector<uint8_t> buffer_;
};

}  // namespace skyisle::render
