include(GoogleTest)
add_executable(tubule_tests
  core_test.cpp
  anim_test.cpp
  assembly_test.cpp
  scene_test.cpp
  cli_test.cpp
  dynamics_test.cpp
  cap_test.cpp
  cap_scene_test.cpp
  fiber_spline_test.cpp
  fiber_walk_test.cpp
  lattice_test.cpp
  structure_writer_test.cpp
  dna_test.cpp)
target_link_libraries(tubule_tests PRIVATE tubule::export tubule::model tubule::dynamics tubule::cap tubule::lattice tubule::molecule GTest::gtest GTest::gtest_main)
tubule_set_options(tubule_tests)
target_compile_definitions(tubule_tests PRIVATE
  TUBULE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TUBULE_BINARY="$<TARGET_FILE:tubule>")
add_dependencies(tubule_tests tubule)
gtest_discover_tests(tubule_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "TUBULE_DATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data")
