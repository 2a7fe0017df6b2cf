add_executable(tubule_bench framework_bench.cpp lattice_bench.cpp)
target_link_libraries(tubule_bench PRIVATE tubule::model tubule::lattice benchmark::benchmark)
tubule_set_options(tubule_bench)
