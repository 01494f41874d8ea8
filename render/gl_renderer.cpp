// render/gl_renderer.cpp — GL 3.3 core. Entry points come from OSMesaGetProcAddress
// so they can never bind to glvnd's libOpenGL (which libGLU drags in).
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include "render/gl_renderer.h"

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>

namespace skyisle::render {

namespace {
// Pixel-space vertices -> clip space; u < 0 marks flat-coloured geometry, else
// the colour's alpha is modulated by the font atlas coverage.
const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
uniform vec2 u_viewport;
out vec2 v_uv;
out vec4 v_color;
void main() {
  v_uv = a_uv;
  v_color = a_color;
  gl_Position = vec4(a_pos.x / u_viewport.x * 2.0 - 1.0, 1.0 - a_pos.y / u_viewport.y * 2.0, 0.0, 1.0);
}
)";
const char* kFragmentShader = R"(#version 330 core
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_atlas;
out vec4 o_color;
void main() {
  float cover = v_uv.x < 0.0 ? 1.0 : texture(u_atlas, v_uv).r;
  o_color = vec4(v_color.rgb, v_color.a * cover);
}
)";
}  // namespace

#define SKYISLE_GL_FUNCS(X)                                                                       \
  X(Viewport) X(ClearColor) X(Clear) X(Enable) X(Disable) X(BlendFuncSeparate) X(Finish)         \
  X(GetError) X(PixelStorei) X(GenTextures) X(BindTexture) X(TexImage2D) X(TexParameteri)        \
  X(GenerateMipmap) X(ActiveTexture) X(DeleteTextures) X(GenBuffers) X(BindBuffer) X(BufferData) X(BufferSubData) \
  X(DeleteBuffers) X(GenVertexArrays) X(BindVertexArray) X(DeleteVertexArrays)                   \
  X(EnableVertexAttribArray) X(VertexAttribPointer) X(CreateShader) X(ShaderSource)              \
  X(CompileShader) X(GetShaderiv) X(GetShaderInfoLog) X(CreateProgram) X(AttachShader)           \
  X(LinkProgram) X(GetProgramiv) X(GetProgramInfoLog) X(DeleteShader) X(DeleteProgram)           \
  X(UseProgram) X(GetUniformLocation) X(Uniform2f) X(Uniform1i) X(DrawArrays)

struct GlRenderer::Gl {
#define SKYISLE_GL_MEMBER(name) decltype(&gl##name) name = nullptr;
  SKYISLE_GL_FUNCS(SKYISLE_GL_MEMBER)
#undef SKYISLE_GL_MEMBER
  GLuint program = 0, vao = 0, vbo = 0, atlas = 0;
  GLint u_viewport = -1;
  size_t vbo_capacity = 0;  // bytes; grows, never shrinks
};

GlRenderer::GlRenderer(int width, int height)
    : ctx_(std::make_unique<OsmesaContext>(width, height)), gl_(std::make_unique<Gl>()) {
  Gl& g = *gl_;
#define SKYISLE_GL_LOAD(name)                                                             \
  g.name = reinterpret_cast<decltype(g.name)>(OsmesaContext::proc("gl" #name));          \
  if (!g.name) throw std::runtime_error("OSMesa: missing GL entry point gl" #name);
  SKYISLE_GL_FUNCS(SKYISLE_GL_LOAD)
#undef SKYISLE_GL_LOAD

  auto compile = [](Gl* gp, GLenum kind, const char* src) {
    GLuint sh = gp->CreateShader(kind);
    gp->ShaderSource(sh, 1, &src, nullptr);
    gp->CompileShader(sh);
    GLint compiled = 0;
    gp->GetShaderiv(sh, GL_COMPILE_STATUS, &compiled);
    if (!compiled) {
      char log[1024] = {0};
      gp->GetShaderInfoLog(sh, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("GL: shader compile failed: ") + log);
    }
    return sh;
  };
  GLuint vs = compile(&g, GL_VERTEX_SHADER, kVertexShader);
  GLuint fs = compile(&g, GL_FRAGMENT_SHADER, kFragmentShader);
  g.program = g.CreateProgram();
  g.AttachShader(g.program, vs);
  g.AttachShader(g.program, fs);
  g.LinkProgram(g.program);
  g.DeleteShader(vs);
  g.DeleteShader(fs);
  GLint ok = 0;
  g.GetProgramiv(g.program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[1024] = {0};
    g.GetProgramInfoLog(g.program, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("GL: shader link failed: ") + log);
  }
  g.UseProgram(g.program);
  g.u_viewport = g.GetUniformLocation(g.program, "u_viewport");
  g.Uniform1i(g.GetUniformLocation(g.program, "u_atlas"), 0);

  g.GenVertexArrays(1, &g.vao);
  g.BindVertexArray(g.vao);
  g.GenBuffers(1, &g.vbo);
  g.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
  g.EnableVertexAttribArray(0);
  g.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, x)));
  g.EnableVertexAttribArray(1);
  g.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, u)));
  g.EnableVertexAttribArray(2);
  g.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                        reinterpret_cast<void*>(offsetof(Vertex, rgba)));

  g.ActiveTexture(GL_TEXTURE0);
  g.GenTextures(1, &g.atlas);
  g.BindTexture(GL_TEXTURE_2D, g.atlas);
  g.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  g.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, FontAtlas::kAtlasWidth, FontAtlas::kAtlasHeight, 0, GL_RED,
               GL_UNSIGNED_BYTE, font_.pixels().data());
  g.GenerateMipmap(GL_TEXTURE_2D);
  g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  g.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  g.Enable(GL_BLEND);
  // Straight alpha for colour; keep the destination alpha opaque.
  g.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  g.Disable(GL_DEPTH_TEST);
  g.Disable(GL_CULL_FACE);
  if (GLenum e = g.GetError(); e != GL_NO_ERROR)
    throw std::runtime_error("GL: error " + std::to_string(e) + " while creating the renderer");
}

GlRenderer::~GlRenderer() {
  if (!gl_ || !ctx_) return;
  Gl& g = *gl_;
  g.DeleteBuffers(1, &g.vbo);
  g.DeleteVertexArrays(1, &g.vao);
  g.DeleteTextures(1, &g.atlas);
  g.DeleteProgram(g.program);
}

void GlRenderer::draw(const DrawList& list, Image& out) {
  draw_only(list);
  read_into(out);
}

void GlRenderer::draw_only(const DrawList& list) {
  if (list.width <= 0 || list.height <= 0) throw std::invalid_argument("GlRenderer::draw: empty frame size");
  Gl& g = *gl_;
  if (ctx_->width() != list.width || ctx_->height() != list.height)
    ctx_->resize(list.width, list.height);
  else
    ctx_->make_current();
  g.Viewport(0, 0, list.width, list.height);
  g.ClearColor(list.clear.r / 255.0f, list.clear.g / 255.0f, list.clear.b / 255.0f, 1.0f);
  g.Clear(GL_COLOR_BUFFER_BIT);
  g.UseProgram(g.program);
  g.Uniform2f(g.u_viewport, float(list.width), float(list.height));
  g.BindVertexArray(g.vao);
  g.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
  size_t bytes = list.vertices.size() * sizeof(Vertex);
  if (bytes > 0) {
    // Orphan-and-fill: a single upload per frame, capacity only ever grows.
    if (bytes > g.vbo_capacity) g.vbo_capacity = bytes + bytes / 2;
    g.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(g.vbo_capacity), nullptr, GL_STREAM_DRAW);
    g.BufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(bytes), list.vertices.data());
    g.DrawArrays(GL_TRIANGLES, 0, GLsizei(list.vertices.size()));
  }
  g.Finish();
  if (GLenum e = g.GetError(); e != GL_NO_ERROR) throw std::runtime_error("GL: error " + std::to_string(e) + " while drawing");
}

void GlRenderer::read_into(Image& out) const {
  if (out.width != ctx_->width() || out.height != ctx_->height()) out = Image(ctx_->width(), ctx_->height());
  std::memcpy(out.rgba.data(), ctx_->pixels(), out.rgba.size());
}


}  // namespace skyisle::render
