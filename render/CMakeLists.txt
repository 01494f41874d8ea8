# render/ — off-screen drawing. Scene builder (no GL) -> thin GL 3.3 pass
# on an OSMesa context; PNG / video output; image comparison for snapshot tests.
# Depends on sim, OSMesa, GLU (tessellator only), GLM, libpng + zlib (writing PNGs),
# stb_image (reading them back).

find_path(SKYISLE_OSMESA_INCLUDE GL/osmesa.h REQUIRED)
find_library(SKYISLE_OSMESA_LIB OSMesa REQUIRED)
find_library(SKYISLE_GLU_LIB GLU REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_path(SKYISLE_STB_INCLUDE stb_image_write.h PATH_SUFFIXES stb REQUIRED)

# Assets embedded at build time (palette, font): regenerated when the file changes.
set(RENDER_ASSETS
  "palette_json|${CMAKE_CURRENT_SOURCE_DIR}/../assets/palette.json"
  "font_ttf|${CMAKE_CURRENT_SOURCE_DIR}/../assets/fonts/DejaVuSansMono.ttf"
)
set(RENDER_EMBEDDED_SOURCES)
foreach(entry ${RENDER_ASSETS})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 sym)
  list(GET parts 1 file)
  set(out "${CMAKE_CURRENT_BINARY_DIR}/embedded_${sym}.cpp")
  add_custom_command(OUTPUT "${out}"
    COMMAND ${CMAKE_COMMAND} -DINPUT=${file} -DOUTPUT=${out} -DSYMBOL=${sym}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_asset.cmake
    DEPENDS "${file}" ${CMAKE_CURRENT_SOURCE_DIR}/embed_asset.cmake
    COMMENT "Embedding ${file}")
  list(APPEND RENDER_EMBEDDED_SOURCES "${out}")
endforeach()

set(RENDER_SOURCES
  palette.cpp
  text.cpp
  camera.cpp
  scene.cpp
  frame_renderer.cpp
  osmesa_context.cpp
  gl_renderer.cpp
  png_writer.cpp
  image_compare.cpp
  video_writer.cpp
  frame_pipeline.cpp
  replay_renderer.cpp
  reward_tally.cpp
  chart.cpp
)

add_library(skyisle_render STATIC ${RENDER_SOURCES} ${RENDER_EMBEDDED_SOURCES})
set_source_files_properties(${RENDER_SOURCES} PROPERTIES COMPILE_OPTIONS "${SKYISLE_WARNINGS}")
target_include_directories(skyisle_render PUBLIC ${SKYISLE_OSMESA_INCLUDE}
                           PRIVATE ${SKYISLE_STB_INCLUDE})
# OSMesa before GLU: libGLU pulls in glvnd's libOpenGL, and our gl* calls must
# resolve into OSMesa (we also fetch them through OSMesaGetProcAddress).
target_link_libraries(skyisle_render PUBLIC skyisle_sim glm::glm ${SKYISLE_OSMESA_LIB} ${SKYISLE_GLU_LIB}
                      PRIVATE PNG::PNG Threads::Threads)
