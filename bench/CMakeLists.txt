find_package(benchmark REQUIRED)

# Spatial engine and constraint ranges (issue #5).
add_executable(spatial_bench spatial_bench.cc)
target_link_libraries(spatial_bench PRIVATE lama_options lama_constraint_ranges benchmark::benchmark)
target_compile_definitions(spatial_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
