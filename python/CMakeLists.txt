# python/ — the `skyisle` Python package (README "Python"): a pybind11 extension
# `skyisle._core` over sim/, rl/ and render/, plus the pure-Python part
# (PettingZoo-style env, spaces, scenario overrides). Built against the system
# interpreter (/usr/bin/python3, whose Debian packages provide numpy and pytest),
# never a pyenv shim found first on PATH.
# Result: ${CMAKE_BINARY_DIR}/python/skyisle/ — put ${CMAKE_BINARY_DIR}/python on
# PYTHONPATH, or `cmake --install` it into SKYISLE_PYTHON_INSTALL_DIR.

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
set(_skyisle_py_required)
if(SKYISLE_PYTHON STREQUAL "ON")
  set(_skyisle_py_required REQUIRED)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy ${_skyisle_py_required})
if(Python3_FOUND)
  find_package(pybind11 2.10 CONFIG ${_skyisle_py_required})
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "skyisle Python module: not built (needs pybind11-dev, python3-dev, python3-numpy)")
  return()
endif()
message(STATUS "skyisle Python module: ${Python3_EXECUTABLE} (Python ${Python3_VERSION}, numpy ${Python3_NumPy_VERSION})")

# The static libraries end up inside a shared object.
set_target_properties(skyisle_sim skyisle_rl skyisle_render PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(SKYISLE_PY_DIR ${CMAKE_BINARY_DIR}/python/skyisle)
pybind11_add_module(skyisle_core MODULE NO_EXTRAS  # no LTO: the static libraries are not LTO objects
  src/module.cpp
  src/bind_scenario.cpp
  src/bind_battle.cpp
  src/bind_vec_env.cpp
  src/bind_recording.cpp
  src/bind_policy.cpp
  src/bind_render.cpp
  src/convert.cpp
)
target_compile_options(skyisle_core PRIVATE ${SKYISLE_WARNINGS})
target_link_libraries(skyisle_core PRIVATE skyisle_sim skyisle_rl skyisle_render)
set_target_properties(skyisle_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${SKYISLE_PY_DIR})

# Pure-Python files, copied next to the extension (re-copied when they change).
set(SKYISLE_PY_FILES __init__.py spaces.py scenario.py parallel_env.py vec_env.py unit_groups.py replay.py policy.py)
foreach(f ${SKYISLE_PY_FILES})
  configure_file(skyisle/${f} ${SKYISLE_PY_DIR}/${f} COPYONLY)
endforeach()

# `cmake --install BUILD --component python`: the package for the system Python 3,
# in a folder already on its sys.path (Debian: /usr/local/lib/python3.X/dist-packages).
set(SKYISLE_PYTHON_INSTALL_DIR
    "/usr/local/lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE PATH "Where `cmake --install` puts the skyisle Python package")
install(TARGETS skyisle_core LIBRARY DESTINATION ${SKYISLE_PYTHON_INSTALL_DIR}/skyisle COMPONENT python)
foreach(f ${SKYISLE_PY_FILES})
  install(FILES skyisle/${f} DESTINATION ${SKYISLE_PYTHON_INSTALL_DIR}/skyisle COMPONENT python)
endforeach()

# pytest suites (tests/python), run by ctest with the system interpreter.
if(SKYISLE_BUILD_TESTS)
  file(GLOB SKYISLE_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/python/test_*.py)
  foreach(t ${SKYISLE_PY_TESTS})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SKYISLE_BIN=$<TARGET_FILE:skyisle>;SKYISLE_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
      LABELS python TIMEOUT 900)
  endforeach()
endif()
