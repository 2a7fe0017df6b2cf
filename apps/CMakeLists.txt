add_executable(tubule
  tubule/main.cpp
  tubule/cmd_validate.cpp
  tubule/cmd_export.cpp
  tubule/cmd_schema.cpp
  tubule/cmd_info.cpp)
target_link_libraries(tubule PRIVATE tubule::export tubule::model tubule::molecule CLI11::CLI11)
tubule_set_options(tubule)
set_target_properties(tubule PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
