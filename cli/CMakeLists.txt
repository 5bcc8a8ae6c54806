configure_file(version.h.in ${PROJECT_BINARY_DIR}/generated/lama_version.h @ONLY)

lama_library(lama_cli_lib
  SOURCES output.cc cmd_check.cc
  DEPS lama_model nlohmann_json::nlohmann_json fmt::fmt CLI11::CLI11)
target_sources(lama_cli_lib PRIVATE cmd_render.cc)
target_link_libraries(lama_cli_lib PUBLIC lama_render)
target_sources(lama_cli_lib PRIVATE cmd_exec.cc)
target_link_libraries(lama_cli_lib PUBLIC lama_llama lama_goal lama_robot_factory)

add_executable(lama main.cc)
target_link_libraries(lama PRIVATE lama_cli_lib)
set_target_properties(lama PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# lama physics-check (issue #3): the physics calibration experiments.
lama_library(lama_cli_physics SOURCES cmd_physics_check.cc
  DEPS lama_physics_checks lama_model nlohmann_json::nlohmann_json fmt::fmt CLI11::CLI11)
target_compile_definitions(lama_cli_physics PRIVATE LAMA_DATA_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lama PRIVATE lama_cli_physics)
# lama where (issue #5): constraint ranges for users writing scenes.
target_sources(lama_cli_lib PRIVATE cmd_where.cc)
target_link_libraries(lama_cli_lib PUBLIC lama_constraint_ranges)
# lama run (issue #9): the regression run with validation, faults, frames and video; the pipeline
# is a library for lama montecarlo (issue #10).
lama_library(lama_run_pipeline SOURCES run_pipeline.cc
  DEPS lama_validation lama_sim_robot lama_render lama_goal lama_common lama_model nlohmann_json::nlohmann_json
       fmt::fmt)
target_link_libraries(lama_run_pipeline PUBLIC lama_cli_lib)
# The complete plan compile and run use: the scenario's, else the Assembly Planner's (#8).
lama_library(lama_cli_complete_plan SOURCES complete_plan.cc DEPS lama_assembly lama_model lama_reader)
target_compile_definitions(lama_cli_complete_plan PRIVATE LAMA_DATA_DIR="${PROJECT_SOURCE_DIR}")
lama_library(lama_cli_run SOURCES cmd_run.cc
  DEPS lama_run_pipeline lama_feedback lama_cli_complete_plan CLI11::CLI11)
target_compile_definitions(lama_cli_run PRIVATE LAMA_DATA_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lama PRIVATE lama_cli_run)
# lama grasps, lama path (issue #6): grasp sets and collision-free paths.
target_sources(lama_cli_lib PRIVATE pickplace_io.cc cmd_grasps.cc cmd_path.cc)
target_link_libraries(lama_cli_lib PUBLIC lama_pickplace)
# lama compile (issue #7): the feedback planner.
lama_library(lama_cli_compile SOURCES cmd_compile.cc
  DEPS lama_feedback lama_llama lama_model lama_cli_complete_plan fmt::fmt CLI11::CLI11)
target_compile_definitions(lama_cli_compile PRIVATE LAMA_DATA_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lama_cli_compile PUBLIC lama_cli_lib)
target_link_libraries(lama PRIVATE lama_cli_compile)
# lama montecarlo and lama merge (issue #10): Monte-Carlo studies on the run pipeline.
lama_library(lama_cli_montecarlo SOURCES cmd_montecarlo.cc
  DEPS lama_montecarlo lama_feedback lama_cli_complete_plan CLI11::CLI11)
target_compile_definitions(lama_cli_montecarlo PRIVATE LAMA_DATA_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lama PRIVATE lama_cli_montecarlo)
# lama plan (issue #8): the assembly planner.
lama_library(lama_cli_plan SOURCES cmd_plan.cc
  DEPS lama_assembly lama_assembly_physics lama_model fmt::fmt CLI11::CLI11)
target_compile_definitions(lama_cli_plan PRIVATE LAMA_DATA_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(lama PRIVATE lama_cli_plan)
