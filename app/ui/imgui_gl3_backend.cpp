// app/ui/imgui_gl3_backend.cpp — compiles Dear ImGui's unmodified OpenGL3 backend
// (third_party/) against Mesa's own GL prototypes. Its bundled loader dlopens
// libGL and fails under OSMesa (skyisle's only GL), so the custom-loader path is chosen and
// <GL/gl.h>, <GL/glext.h> come first with GL_GLEXT_PROTOTYPES.
#define IMGUI_IMPL_OPENGL_LOADER_CUSTOM
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>

#include "third_party/imgui_impl_opengl3.cpp"
