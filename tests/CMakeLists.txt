find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests, one executable per module, labelled with the module.
lama_test(geometry_test LABEL engine
  SOURCES engine/rigid_transform_test.cc engine/feature_test.cc engine/part_test.cc
  DEPS lama_geometry lama_model)
lama_test(model_test LABEL engine
  SOURCES engine/scene_loader_test.cc engine/placement_test.cc engine/goal_test.cc
          engine/atomic_file_test.cc
  DEPS lama_model lama_goal)
lama_test(reader_test LABEL llama
  SOURCES llama/reader_test.cc
  DEPS lama_reader)

lama_test(strategy_test LABEL feedback
  SOURCES feedback/strategy_test.cc
  DEPS lama_strategy)

# End-to-end tests drive the `lama` executable.
add_library(lama_cli_runner STATIC e2e/cli_runner.cc)
target_include_directories(lama_cli_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(lama_cli_runner PUBLIC LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  LAMA_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(lama_cli_runner PUBLIC lama_options)
lama_test(e2e_check_test LABEL e2e
  SOURCES e2e/check_test.cc
  DEPS lama_cli_runner lama_geometry nlohmann_json::nlohmann_json)
add_dependencies(e2e_check_test lama)

# renders/: meshes, images, the offscreen renderer, golden pictures, frames and video.
lama_test(render_test LABEL render
  SOURCES render/part_mesh_test.cc render/renderer_test.cc render/video_test.cc
          render/image_test.cc
  DEPS lama_render lama_model nlohmann_json::nlohmann_json)
lama_test(render_cli_test LABEL render LABELS e2e
  SOURCES render/render_cli_test.cc
  DEPS lama_cli_runner lama_render lama_model)
add_dependencies(render_cli_test lama)
# LLAMA: checker, interpreter, kinematic robot, and the golden table of programs (issue #4).
lama_test(llama_test LABEL llama
  SOURCES llama/golden_test.cc llama/checker_test.cc llama/motion_test.cc
          llama/interpreter_test.cc llama/kinematic_robot_test.cc
  DEPS lama_llama lama_kinematic_robot lama_model)
lama_test(exec_cli_test LABEL llama LABELS e2e
  SOURCES llama/exec_cli_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(exec_cli_test lama)
# The Bullet world and the simulated Little Robot (issue #3).
lama_test(physics_test LABEL physics
  SOURCES physics/part_pieces_test.cc physics/physics_world_test.cc physics/robot_parts_test.cc
          physics/cylinder_face_collision_test.cc physics/simulated_robot_test.cc
          physics/packed_solver_test.cc
  # Bullet too: cylinder_face_collision_test.cc tests a bound of engine/physics's internals.
  DEPS lama_physics lama_sim_robot lama_model PkgConfig::BULLET64)
lama_test(physics_checks_test LABEL physics
  SOURCES physics/physics_checks_test.cc
  DEPS lama_physics_checks lama_model)
# Every check runs (about 25 s under ASan): slow, and e2e like the other CLI tests.
lama_test(e2e_physics_check_test LABEL slow LABELS e2e
  SOURCES e2e/physics_check_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(e2e_physics_check_test lama)
lama_test(e2e_physics_check_input_test LABEL e2e
  SOURCES e2e/physics_check_input_test.cc
  DEPS lama_cli_runner)
add_dependencies(e2e_physics_check_input_test lama)
# Spatial modeling (issue #5).
lama_test(spatial_test LABEL spatial
  SOURCES spatial/convex_polyhedron_test.cc spatial/interval_test.cc spatial/box_set_test.cc
          spatial/intersection_test.cc spatial/swept_volume_test.cc
          spatial/interaction_volume_test.cc spatial/findspace_test.cc spatial/contacts_test.cc
          spatial/placement_check_test.cc
  DEPS lama_spatial)

# Constraint ranges (issue #5): the solver, and `lama where` end to end.
lama_test(constraints_test LABEL constraints
  SOURCES constraints/range_solver_test.cc
  DEPS lama_constraint_ranges lama_goal lama_model)
lama_test(where_cli_test LABEL constraints
  SOURCES constraints/where_cli_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(where_cli_test lama)
# lama run: result files, validation, faults, frames (issue #9).
lama_test(run_cli_test LABEL e2e
  SOURCES e2e/run_cli_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(run_cli_test lama)
lama_test(validation_test LABEL llama
  SOURCES llama/validation_test.cc
  DEPS lama_validation)
# report.html: unit tests, and the page in headless Chromium (issue #9).
lama_test(report_test LABEL render
  SOURCES render/report_test.cc
  DEPS lama_render)
lama_test(report_browser_test LABEL render LABELS e2e
  SOURCES render/report_browser_test.cc
  DEPS lama_cli_runner)
add_dependencies(report_browser_test lama)
# Issue #4's study of the rod-on-pin examples on the Bullet robot: 3 seeds always, 20 seeds slow.
# `heavy`: many whole simulated runs through the CLI, minutes under ASan; they run in the release
# pass only (the code they drive is covered under ASan by the other tests).
lama_test(e2e_rod_on_pin_study_test LABEL e2e LABELS heavy
  SOURCES e2e/rod_on_pin_study_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(e2e_rod_on_pin_study_test lama)
lama_test(e2e_rod_on_pin_study_full_test LABEL slow
  SOURCES e2e/rod_on_pin_study_full_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(e2e_rod_on_pin_study_full_test lama)
# The second assembly (issue #8): planned, compiled and run end to end.
lama_test(e2e_collar_on_shaft_test LABEL e2e LABELS assembly
  SOURCES e2e/collar_on_shaft_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(e2e_collar_on_shaft_test lama)
# Pick and place (issue #6): grasp sets, pruning, choice, paths; Fig 4.20 (IV.8).
lama_test(pickplace_test LABEL pickplace
  SOURCES pickplace/fig4_20_test.cc pickplace/path_test.cc pickplace/gset_test.cc
  DEPS lama_pickplace lama_model)
target_compile_definitions(pickplace_test PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lama_test(pickplace_cli_test LABEL pickplace
  SOURCES pickplace/cli_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(pickplace_cli_test lama)
# The whole piston plan compiled and executed under noise (issues #7 and #9: lama exec on two seeds,
# lama run on ten, four faults): about 3 min of CPU in a release build, so slow too (not run under
# the sanitizers).
lama_test(e2e_piston_assembly_test LABEL feedback LABELS slow e2e
  SOURCES e2e/piston_assembly_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(e2e_piston_assembly_test lama)
# The feedback planner (issue #7): qualitative simulation, code generation, lama compile.
lama_test(feedback_compile_test LABEL feedback LABELS e2e
  SOURCES feedback/compile_test.cc
  DEPS lama_feedback lama_llama lama_model lama_cli_runner)
add_dependencies(feedback_compile_test lama)
# Monte-Carlo studies (issue #10). The study reproducing the thesis's claim takes about 30 s on two
# cores: its label matches both -L montecarlo and -LE slow.
lama_test(montecarlo_test LABEL montecarlo
  SOURCES montecarlo/montecarlo_test.cc
  DEPS lama_montecarlo)
lama_test(montecarlo_cli_test LABEL montecarlo LABELS heavy
  SOURCES montecarlo/montecarlo_cli_test.cc
  DEPS lama_cli_runner lama_montecarlo nlohmann_json::nlohmann_json)
add_dependencies(montecarlo_cli_test lama)
lama_test(montecarlo_study_test LABEL slow_montecarlo
  SOURCES montecarlo/force_vs_position_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(montecarlo_study_test lama)
# The assembly planner (issue #8).
lama_test(assembly_test LABEL assembly
  SOURCES assembly/operators_test.cc assembly/planner_test.cc
  DEPS lama_assembly lama_model)
target_compile_definitions(assembly_test PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lama_test(assembly_cli_test LABEL assembly LABELS e2e
  SOURCES assembly/plan_cli_test.cc
  DEPS lama_cli_runner nlohmann_json::nlohmann_json)
add_dependencies(assembly_cli_test lama)
lama_test(assembly_physics_test LABEL assembly
  SOURCES assembly/stability_test.cc
  DEPS lama_assembly_physics lama_assembly lama_model)
target_compile_definitions(assembly_physics_test PRIVATE LAMA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
