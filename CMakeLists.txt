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
# `skyisle experiment` under mpirun (docs/distributed.md): AUTO builds it when
# OpenMPI (libopenmpi-dev) is found; ON requires it; OFF leaves --jobs only.
get_property(_skyisle_mpi_type CACHE SKYISLE_MPI PROPERTY TYPE)
if(_skyisle_mpi_type STREQUAL "BOOL")   # a build folder from when this was an OFF option
  set(SKYISLE_MPI AUTO CACHE STRING "Spread experiment runs over MPI ranks: AUTO, ON or OFF" FORCE)
endif()
set(SKYISLE_MPI AUTO CACHE STRING "Spread experiment runs over MPI ranks: AUTO, ON or OFF")
set(SKYISLE_HAVE_MPI OFF)
if(NOT SKYISLE_MPI STREQUAL "OFF")
  if(SKYISLE_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS C)
  else()
    find_package(MPI QUIET COMPONENTS C)
  endif()
  if(MPI_C_FOUND)
    set(SKYISLE_HAVE_MPI ON)
    message(STATUS "MPI: skyisle experiment runs under mpirun (${MPI_C_LIBRARIES})")
  else()
    message(STATUS "MPI: not found; skyisle experiment runs in one process (--jobs)")
  endif()
endif()
# Python module `skyisle` (python/, README "Python"): AUTO builds it when pybind11
# and the system Python 3 with numpy are found; ON requires them; OFF skips it.
set(SKYISLE_PYTHON AUTO CACHE STRING "Build the skyisle Python module: AUTO, ON or OFF")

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
# libFuzzer harnesses (tests/fuzz/): only with a clang that links -fsanitize=fuzzer;
# scripts/fuzz.sh configures such a build (clang-19) and runs them.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }]] SKYISLE_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(SKYISLE_HAVE_LIBFUZZER)
    add_subdirectory(tests/fuzz)
  endif()
endif()
if(NOT SKYISLE_PYTHON STREQUAL "OFF")
  add_subdirectory(python)
endif()
