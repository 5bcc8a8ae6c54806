find_package(benchmark REQUIRED)

# LLAMA interpreter: statements per second on the kinematic robot (issue #4).
add_executable(llama_bench llama_bench.cc)
target_link_libraries(llama_bench PRIVATE lama_llama lama_kinematic_robot lama_model
                                          benchmark::benchmark)
target_compile_definitions(llama_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
