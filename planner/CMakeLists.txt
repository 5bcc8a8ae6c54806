# planner/: assembly/, pickplace/, feedback/ (issues #6-#8).
lama_library(lama_strategy SOURCES feedback/strategy.cc DEPS lama_model lama_reader)
