# tests/ mirrors the modules: one test file per source file (MuJoCo habit).
include(GoogleTest)
add_subdirectory(sim)
add_subdirectory(rl)
add_subdirectory(render)
add_subdirectory(app)
add_subdirectory(cli)
