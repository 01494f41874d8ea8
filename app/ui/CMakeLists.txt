# app/ui/ — the Dear ImGui interface: scenario editor, replay viewer,
# training dashboard, headless UI scripts. Renders through OSMesa (no display or GPU needed).
find_library(SKYISLE_IMGUI_LIB NAMES imgui PATHS /usr/lib/x86_64-linux-gnu REQUIRED)
find_path(SKYISLE_IMGUI_INCLUDE imgui.h PATH_SUFFIXES imgui REQUIRED)
# Debian's libimgui.a leaves stb_rect_pack / stb_truetype to the system libstb.
find_library(SKYISLE_STB_LIB NAMES stb REQUIRED)

# ImGui's OpenGL3 backend (third_party/, unmodified) with the custom loader.
add_library(skyisle_imgui_gl3 STATIC imgui_gl3_backend.cpp)
target_include_directories(skyisle_imgui_gl3 PUBLIC ${SKYISLE_IMGUI_INCLUDE} ${SKYISLE_IMGUI_INCLUDE}/backends)
target_compile_options(skyisle_imgui_gl3 PRIVATE -w)   # third-party code: not ours to warn on

set(UI_SOURCES
  imgui_backend.cpp
  widget_registry.cpp
  editor_state.cpp
  editor_panels.cpp
  viewport.cpp
  replay_viewer.cpp
  dashboard.cpp
  ui_app.cpp
  ui_script.cpp
  window_host.cpp
)
add_library(skyisle_ui STATIC ${UI_SOURCES})
target_compile_options(skyisle_ui PRIVATE ${SKYISLE_WARNINGS})
target_include_directories(skyisle_ui PUBLIC ${SKYISLE_IMGUI_INCLUDE} ${SKYISLE_IMGUI_INCLUDE}/backends)
# OSMesa first: our gl* calls must resolve into OSMesa, not glvnd's libOpenGL
# (which GLU, used by render/, pulls in).
target_link_libraries(skyisle_ui PUBLIC ${SKYISLE_OSMESA_LIB} skyisle_render skyisle_sim skyisle_imgui_gl3
  ${SKYISLE_IMGUI_LIB} ${SKYISLE_STB_LIB} nlohmann_json::nlohmann_json)

# Window mode (skyisle gui): GLFW for the window and input, Xlib to show the
# OSMesa pixels (window_host.h explains why no GL context is asked of GLFW).
if(SKYISLE_GUI_WINDOW)
  find_package(glfw3 REQUIRED)
  find_package(X11 REQUIRED)
  target_compile_definitions(skyisle_ui PRIVATE SKYISLE_HAVE_GLFW=1)
  target_link_libraries(skyisle_ui PUBLIC glfw X11::X11)
endif()
