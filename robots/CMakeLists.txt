# robots/: the robot description files (*.yaml), the Robot interface the LLAMA runtime drives
# (robot.h), and the simulated Little Robot (issue #3).
lama_library(lama_robot SOURCES robot.cc DEPS lama_model)

# A kinematic stand-in robot (boxes in configuration space, exact forces) for fast tests of the
# LLAMA runtime (issue #4), and the one place `lama exec` makes its robot.
lama_library(lama_kinematic_robot SOURCES kinematic_robot.cc DEPS lama_robot lama_model fmt::fmt)
lama_library(lama_robot_factory SOURCES robot_factory.cc DEPS lama_kinematic_robot lama_sim_robot)
# The Little Robot simulated in Bullet (issue #3): servoed axes, the force-sensing wrist, the grip,
# seeded errors and noise.
lama_library(lama_sim_robot
  SOURCES random_streams.cc sensor_noise.cc axis_profile.cc simulated_little_robot.cc
  DEPS lama_robot lama_physics fmt::fmt)

# The calibration experiments of `lama physics-check`, shared with the tests and the benchmark.
lama_library(lama_physics_checks SOURCES physics_checks.cc DEPS lama_sim_robot fmt::fmt)
