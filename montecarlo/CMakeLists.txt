# Monte-Carlo error studies (issue #10): seeded trials of the lama run pipeline in worker
# processes, a durable SQLite trial store, exports, shards and their merge.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
lama_library(lama_montecarlo
  SOURCES distribution.cc varied_parameter.cc study.cc trial_store.cc export.cc runner.cc
  DEPS lama_run_pipeline lama_goal lama_model lama_sim_robot lama_render nlohmann_json::nlohmann_json
       fmt::fmt
  PRIVATE_DEPS PkgConfig::SQLITE3)

# Optional: the MPI launcher (docs/montecarlo.md). Built only where OpenMPI (or another MPI) is
# installed; without one it is skipped and the shards run as separate processes (Slurm, or two
# local processes and lama merge).
find_package(MPI QUIET COMPONENTS C)
if(MPI_C_FOUND)
  add_executable(lama_mpi mpi_main.cc)
  target_link_libraries(lama_mpi PRIVATE lama_cli_montecarlo lama_montecarlo MPI::MPI_C)
  set_target_properties(lama_mpi PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  message(STATUS "MPI found: building lama_mpi")
else()
  message(STATUS "MPI not found: lama_mpi (the MPI launcher of lama montecarlo) is skipped")
endif()
