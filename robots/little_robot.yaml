# The Little Robot System of the MIT AI Laboratory [Silver] as the thesis describes it (I.1, Fig 1.2,
# Fig 4.7, Appendix 1). Format: docs/robots.md.
#   [T] thesis  [C] chosen here (the thesis gives no figure)
lama: robot
name: little-robot
units: in

axes:
  # Hand position over the table (H's origin in T). On the real robot the xy table moves under
  # the arm; the testbed moves the hand instead, which gives the same relative motion.
  x:   {travel: [-5, 5], home: 0, speed: 1.0, accel: 5.0, accuracy: 0.005, resolution: 0.001}  # [T] accuracy, resolution (I.1)
  y:   {travel: [-5, 5], home: 0, speed: 1.0, accel: 5.0, accuracy: 0.005, resolution: 0.001}  # [T]
  z:   {travel: [0, 4], home: 3.0, speed: 1.0, accel: 5.0, accuracy: 0.005, resolution: 0.001} # [T]
  rz:  {travel: [-180 deg, 180 deg], home: 0, speed: 90 deg, accel: 360 deg,
        accuracy: 0.05 deg, resolution: 0.01 deg}                                               # [C]
  g:   {travel: [0, 1.25], home: 1.0, speed: 0.5, accel: 2.0, accuracy: 0.002, resolution: 0.001} # [C]
  vry: {travel: [-90 deg, 90 deg], home: 0, speed: 45 deg, accel: 180 deg,
        accuracy: 0.05 deg, resolution: 0.01 deg}                                               # [C] VI.2: -90, 0, +90
  vg:  {travel: [0, 1.0], home: 0.6, speed: 0.5, accel: 2.0, accuracy: 0.002, resolution: 0.001} # [C]

hand:                       # Fig 4.7's disembodied hand [C dimensions]
  wrist: [1.2, 0.8, 1.0]    # WX WY WZ
  finger: [0.12, 0.3, 0.9]  # FX FY FZ: fingers below the wrist, closing along the wrist's x
                            # FZ: long enough to take the piston with the rod standing in it
                            # (Fig 1.3 (c)), short enough that the wrist meets the rod's
                            # shaft-end over the bar's lowest grasps (IV.8): docs/pickplace.md
  max_opening: 1.2
  grip_force: 15            # N
  material: finger-rubber

vise:
  grip_force: 150           # N

sensor:                     # the force-sensing wrist (I.1) [C figures]
  force_range: 40           # N per axis
  torque_range: 2.0         # N m
  noise: {force_sigma: 0.02, force_bias: 0.01, force_quantum: 0.005,
          torque_sigma: 0.0005, torque_quantum: 0.0002}

parameters:                 # LLAMA's parameter table (V.3.2): newtons unless noted [C]
  detect-contact: 0.5       # the global threshold for motions that may touch something
  emergency-stop: 20.0      # the higher threshold for motions that should touch nothing
  maintain-contact: 1.0     # MATE: keep this force against the hole's side (see docs/robots.md)
  landing-force: 0.5
  inserting-force: 2.0
  edge-finding-force: 0.3
  contact-force: 0.3
  force-tolerance: 0.1      # LLAMA's `=` on forces holds within this (5 sigma of the noise, V.1.1)
  torque-tolerance: 0.002   # N m: `=` on RFORCE (4 sigma of the torque noise)

time_limit: 0.5             # s without perceptible motion ends a motion by TIME (V.3.2)
still_speed: 0.002          # in/s: slower than this is "no perceptible motion"
