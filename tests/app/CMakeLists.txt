# tests for app/ (added with the module)
include(${CMAKE_CURRENT_SOURCE_DIR}/ui_tests.cmake)   # ui_tests (issue 5, app/ui)
