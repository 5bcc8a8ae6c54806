# planner/: assembly/, pickplace/, feedback/ (issues #6-#8).
lama_library(lama_strategy SOURCES feedback/strategy.cc DEPS lama_model lama_reader)
# The feedback planner (issue #7): qualitative simulation, code generation, error policy.
lama_library(lama_feedback
  SOURCES feedback/insert_setup.cc feedback/contact_sampling.cc feedback/peg_in_hole_planner.cc
          feedback/error_policy.cc feedback/compiler.cc
  DEPS lama_strategy lama_spatial lama_model nlohmann_json::nlohmann_json fmt::fmt)
