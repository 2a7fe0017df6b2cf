add_executable(tubule_bench framework_bench.cpp)
target_link_libraries(tubule_bench PRIVATE tubule::model benchmark::benchmark)
tubule_set_options(tubule_bench)
