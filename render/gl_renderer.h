// render/gl_renderer.h — the thin GL pass (two-stage rendering, stage two): one
// VBO upload and one draw call per DrawList, one shader pair (embedded below in
// gl_renderer.cpp), the font atlas as a single R8 texture with mipmaps.
#pragma once
#include <memory>

#include "render/draw_list.h"
#include "render/image.h"
#include "render/osmesa_context.h"
#include "render/text.h"

namespace skyisle::render {

class GlRenderer {
 public:
  // Bakes the font atlas, creates the OSMesa context (once) and the GL objects;
  // throws std::runtime_error.
  explicit GlRenderer(int width = 1280, int height = 720);
  ~GlRenderer();
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // Draws `list` at list.width x list.height and reads the frame into `out`
  // (resized only when the size changes). Throws on a GL error.
  void draw(const DrawList& list, Image& out);
  // The two halves of draw(): render and wait for the frame (glFinish), then
  // copy it into `out` (timed separately by the replay renderer).
  void draw_only(const DrawList& list);
  void read_into(Image& out) const;
  const OsmesaContext& context() const { return *ctx_; }
  // The atlas uploaded as the text texture; scene builders must lay text out with it.
  const FontAtlas& font() const { return font_; }

 private:
  struct Gl;
  FontAtlas font_;
  std::unique_ptr<OsmesaContext> ctx_;
  std::unique_ptr<Gl> gl_;
};

}  // namespace skyisle::render
