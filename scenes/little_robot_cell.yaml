# The Little Robot's workcell (thesis I.1, Fig 1.2): the xy table and the vise that rotates
# about y. Format: docs/scenes.md. Frames: T at the center of the table's top face, z up;
# V on the vise's rotation axis midway between the jaws (docs/notation.md).
lama: scene
units: in

include: [materials.yaml]

workcell:
  table:
    size: [12, 12, 1]
    material: table-steel
  vise:
    pivot: [2.0, 0.0, 1.0]      # the rotation axis 1 in above the table
    angle: 0 deg                # vry = 0: a clamped pin lies horizontal, along T's x
    opening: 0.6                # jaws open
    jaw: {size: [0.2, 0.3, 0.4]}                  # each jaw; they span V's x in [-0.2, 0]
    pedestal: {size: [0.3, 1.0, 0.65], center: [1.85, 0.0, 0.325]}
                                # fixed; its top (0.65) is below the jaws' rotation sweep (0.717)
    material: vise-steel
