# UI tests: headless ImGui sessions over OSMesa — scripted editing,
# undo/redo, bad input, snapshot goldens (tests/golden/ui/).
add_executable(ui_tests
  ${CMAKE_CURRENT_LIST_DIR}/test_editor_state.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_editor_rows.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_dashboard.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_ui_script.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_ui_snapshots.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_map_view.cpp
)
target_compile_options(ui_tests PRIVATE ${SKYISLE_WARNINGS})
target_link_libraries(ui_tests PRIVATE skyisle_ui GTest::gtest_main)
gtest_discover_tests(ui_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
# The window test runs the real `skyisle gui` under Xvfb (test_ui_window.cpp).
target_sources(ui_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/test_ui_window.cpp)
if(TARGET skyisle)
  add_dependencies(ui_tests skyisle)
  target_compile_definitions(ui_tests PRIVATE SKYISLE_BINARY="$<TARGET_FILE:skyisle>")
endif()
