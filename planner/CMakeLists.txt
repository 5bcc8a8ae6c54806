# planner/: assembly/, pickplace/, feedback/ (issues #6-#8).
