# planner/: assembly/, pickplace/, feedback/ (issues #6-#8).
lama_library(lama_strategy SOURCES feedback/strategy.cc DEPS lama_model lama_reader)
# Pick and place (issue #6): grasp sets, pruning, grasp choice, collision-free paths (thesis ch. IV).
lama_library(lama_pickplace
  SOURCES pickplace/gset.cc pickplace/prune.cc pickplace/pickplace.cc pickplace/path.cc
  DEPS lama_spatial fmt::fmt)
# The feedback planner (issue #7): qualitative simulation, code generation, error policy.
lama_library(lama_feedback
  SOURCES feedback/insert_setup.cc feedback/contact_sampling.cc feedback/peg_in_hole_planner.cc
          feedback/error_policy.cc feedback/pick_place_steps.cc feedback/compiler.cc
  DEPS lama_strategy lama_pickplace lama_spatial lama_model lama_goal nlohmann_json::nlohmann_json
       fmt::fmt)
# The assembly planner (issue #8): operators as data, planning as constraint satisfaction (ch. VI).
lama_library(lama_assembly
  SOURCES assembly/operators.cc assembly/planner.cc
  DEPS lama_pickplace lama_model lama_reader nlohmann_json::nlohmann_json fmt::fmt)
# Stability by physics for the assembly planner (issue #8, thesis Fig 6.2): the Bullet world.
lama_library(lama_assembly_physics SOURCES assembly/stability.cc
  DEPS lama_assembly lama_physics lama_spatial lama_model fmt::fmt)
