# robots/: the robot description files (*.yaml) and, from issue #3, the Robot interface and the
# simulated Little Robot.
