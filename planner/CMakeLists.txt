# planner/: assembly/, pickplace/, feedback/ (issues #6-#8).
lama_library(lama_strategy SOURCES feedback/strategy.cc DEPS lama_model lama_reader)
# Pick and place (issue #6): grasp sets, pruning, grasp choice, collision-free paths (thesis ch. IV).
lama_library(lama_pickplace
  SOURCES pickplace/gset.cc pickplace/prune.cc pickplace/pickplace.cc pickplace/path.cc
  DEPS lama_spatial fmt::fmt)
