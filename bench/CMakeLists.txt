find_package(benchmark REQUIRED)

# Steps per second of the simulated Little Robot in the full piston scene (issue #3).
add_executable(physics_bench physics_bench.cc)
target_link_libraries(physics_bench PRIVATE lama_options lama_sim_robot benchmark::benchmark)
target_compile_definitions(physics_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
