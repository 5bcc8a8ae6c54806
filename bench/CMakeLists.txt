find_package(benchmark REQUIRED)

# Rendering frames per second at 640x480 (issue #9: goal >= 30).
add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE lama_render lama_model benchmark::benchmark)
target_include_directories(render_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(render_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# LLAMA interpreter: statements per second on the kinematic robot (issue #4).
add_executable(llama_bench llama_bench.cc)
target_link_libraries(llama_bench PRIVATE lama_llama lama_kinematic_robot lama_model
                                          benchmark::benchmark)
target_compile_definitions(llama_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Steps per second of the simulated Little Robot in the full piston scene (issue #3).
add_executable(physics_bench physics_bench.cc)
target_link_libraries(physics_bench PRIVATE lama_options lama_sim_robot benchmark::benchmark)
target_compile_definitions(physics_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The fit study behind the physics settings (docs/physics.md): prints tables, not a benchmark.
add_executable(physics_fit_study physics_fit_study.cc)
target_link_libraries(physics_fit_study PRIVATE lama_options lama_sim_robot)
target_compile_definitions(physics_fit_study PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Spatial engine and constraint ranges (issue #5).
add_executable(spatial_bench spatial_bench.cc)
target_link_libraries(spatial_bench PRIVATE lama_options lama_constraint_ranges benchmark::benchmark)
target_compile_definitions(spatial_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# A whole lama run, wall time and simulated time per wall second (issue #9: goal >= 50).
add_executable(run_bench run_bench.cc)
target_link_libraries(run_bench PRIVATE lama_run_pipeline lama_feedback benchmark::benchmark)
target_include_directories(run_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(run_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The grasp-set method against generate-and-test on Fig 4.20 (issue #6, thesis IV.1.1).
add_executable(pickplace_bench pickplace_bench.cc)
target_link_libraries(pickplace_bench PRIVATE lama_options lama_pickplace lama_model fmt::fmt)
target_compile_definitions(pickplace_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Feedback planner: compile time of an INSERT (issue #7; goal for the piston plan: < 2 s).
add_executable(feedback_bench feedback_bench.cc)
target_link_libraries(feedback_bench PRIVATE lama_options lama_feedback benchmark::benchmark)
target_compile_definitions(feedback_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Monte-Carlo trials per second per core and the speed-up from one core to two (issue #10).
add_executable(montecarlo_bench montecarlo_bench.cc)
target_link_libraries(montecarlo_bench PRIVATE lama_montecarlo lama_feedback)
target_compile_definitions(montecarlo_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Assembly planner: plan time of the piston assembly, Fig 1.7 to Fig 1.8 (issue #8).
add_executable(assembly_bench assembly_bench.cc)
target_link_libraries(assembly_bench PRIVATE lama_options lama_assembly lama_assembly_physics lama_model
                                             benchmark::benchmark)
target_compile_definitions(assembly_bench PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
