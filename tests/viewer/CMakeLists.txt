# Viewer tests: unit tests without a window (headless Dear ImGui, the render worker), and the GUI test
# under a virtual X display it starts itself (gui_test.sh; skipped when Xvfb or xdotool is missing).
add_executable(tubule_viewer_tests viewer_test.cpp)
target_link_libraries(tubule_viewer_tests PRIVATE tubule::viewer PkgConfig::IMGUI GTest::gtest GTest::gtest_main)
tubule_set_options(tubule_viewer_tests)
target_compile_definitions(tubule_viewer_tests PRIVATE TUBULE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(tubule_viewer_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "TUBULE_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data" TIMEOUT 120)

add_test(NAME viewer_gui COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gui_test.sh $<TARGET_FILE:tubule> ${PROJECT_SOURCE_DIR})
set_tests_properties(viewer_gui PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 RUN_SERIAL TRUE
  ENVIRONMENT "TUBULE_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data")
