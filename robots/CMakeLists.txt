# robots/: the robot description files (*.yaml), the Robot interface the LLAMA runtime drives
# (robot.h), and the simulated Little Robot (issue #3).
lama_library(lama_robot SOURCES robot.cc DEPS lama_model)

# The Little Robot simulated in Bullet (issue #3): servoed axes, the force-sensing wrist, the grip,
# seeded errors and noise.
lama_library(lama_sim_robot
  SOURCES random_streams.cc sensor_noise.cc axis_profile.cc simulated_little_robot.cc
  DEPS lama_robot lama_physics)

# The calibration experiments of `lama physics-check`, shared with the tests and the benchmark.
lama_library(lama_physics_checks SOURCES physics_checks.cc DEPS lama_sim_robot fmt::fmt)
