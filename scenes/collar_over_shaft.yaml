# The collar held by its boss, its bore in front of the end of the shaft clamped in the vise.
# Format: docs/scenes.md.
lama: scene
units: in
include: [collar_parts.yaml, little_robot_cell.yaml]

workcell:
  vise:
    pivot: [2.0, 0.0, 1.0]
    angle: 0 deg
    opening: 0.300              # closed on the shaft (diameter 0.3)
    jaw: {size: [0.2, 0.3, 0.4]}
    pedestal: {size: [0.3, 1.0, 0.65], center: [1.85, 0.0, 0.325]}
    material: vise-steel
  # The ring's center 0.2 in beyond the shaft's end along T's x (its face 0.05 in clear), on the
  # shaft's axis; the fingers on the boss's faces (g = 0.2), their tips 0.05 above its center.
  hand: {position: [2.80, 0.0, 1.47], angle: 0, opening: 0.2}

placements:
  - part: SHAFT
    frame: VISE
    # Axis along V's x; 0.2 in clamped between the jaws (V x in [-0.2, 0]), 0.6 in sticking out.
    pose: {position: [0.2, 0, 0], angles: [0, pi/2, 0]}
    uncertainty: {position: 0.002, angle: 0.2 deg}
  - part: COLLAR
    frame: HAND
    pose: {position: [0, 0, -0.05]}
    uncertainty: {position: 0.003, angle: 0.3 deg}
