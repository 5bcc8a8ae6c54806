# robots/: the robot description files (*.yaml), the Robot interface the LLAMA runtime drives
# (robot.h), and the simulated Little Robot (issue #3).
lama_library(lama_robot SOURCES robot.cc DEPS lama_model)
