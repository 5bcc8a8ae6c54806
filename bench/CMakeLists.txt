find_package(benchmark REQUIRED)

# Steps per second of the simulated Little Robot in the full piston scene (issue #3).
add_executable(physics_bench physics_bench.cc)
target_link_libraries(physics_bench PRIVATE lama_options lama_sim_robot benchmark::benchmark)
target_compile_definitions(physics_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The fit study behind the physics settings (docs/physics.md): prints tables, not a benchmark.
add_executable(physics_fit_study physics_fit_study.cc)
target_link_libraries(physics_fit_study PRIVATE lama_options lama_sim_robot)
target_compile_definitions(physics_fit_study PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
