# Thesis Fig 4.20 (IV.8): before the rod goes onto the pin. The rod stands upright on the table on
# its small end (the pin-end, its axis along T's x, the shaft-end above); the pin is clamped in the
# vise with the piston on it, the pin pushed 0.25 in into the piston's near boss (the first INSERT
# of Fig 1.7 done), the piston's cavity open upwards. Format: docs/scenes.md.
#
# The rod has no stand here: IV.8 considers only the rod, the table, the vise, the pin and the
# piston (scenes/piston_start.yaml's stand would also block the pin-end's grasps).
lama: scene
units: in
include: [enya15_parts.yaml, little_robot_cell.yaml]

workcell:
  vise:
    pivot: [2.0, 0.0, 1.0]
    angle: 0 deg
    opening: 0.161              # closed on the pin (diameter 0.161)
    jaw: {size: [0.2, 0.3, 0.4]}
    pedestal: {size: [0.3, 1.0, 0.65], center: [1.85, 0.0, 0.325]}
    material: vise-steel
  hand: {position: [0.0, 0.0, 3.0], angle: 0, opening: 1.0}

placements:
  - part: PISTON-PIN
    frame: VISE
    # Axis along V's x: 0.2 in clamped between the jaws (V x in [-0.2, 0]), its tip at V x 0.35
    # (T x 2.35).
    pose: {position: [0.075, 0, 0], angles: [0, pi/2, 0]}
    uncertainty: {position: 0.002, angle: 0.2 deg}
  - part: PISTON
    # Crown down, cavity up (rotated half a turn about x), the pin-hole's axis on the pin's
    # (T z 1.0: the hole is 0.025 in below the body's center, above it once turned over). The
    # near face of the skirt at T x 2.1 = 2.35 - 0.25: the pin is 0.25 in into the piston.
    pose: {position: [2.3945, 0, 0.975], angles: [pi, 0, 0]}
    uncertainty: {position: 0.002, angle: 0.2 deg}
  - part: PISTON-ROD
    # Upright: the bar along T's z, the pin-end's side on the table (its center 0.134 in up, the
    # bar's center 0.444 in above that).
    pose: {position: [-1.5, 0.0, 0.578]}
    uncertainty: {position: 0.01, angle: 1 deg}
