cmake_minimum_required(VERSION 3.22)
project(skyisle VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: benchmarks and training are only meaningful optimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SKYISLE_BUILD_TESTS "Build GoogleTest suites" ON)
option(SKYISLE_BUILD_BENCH "Build Google Benchmark suites" ON)
option(SKYISLE_GUI_WINDOW "Build the GLFW window mode (skyisle gui)" ON)
option(SKYISLE_MPI "Distributed rollouts over OpenMPI (not built yet)" OFF)

set(SKYISLE_WARNINGS -Wall -Wextra)

find_package(box2d REQUIRED)
find_package(glm REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

include_directories(${CMAKE_SOURCE_DIR})
add_compile_definitions(SKYISLE_VERSION="${PROJECT_VERSION}"
                        SKYISLE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_subdirectory(sim)
add_subdirectory(rl)
add_subdirectory(render)
add_subdirectory(app)

if(SKYISLE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SKYISLE_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
