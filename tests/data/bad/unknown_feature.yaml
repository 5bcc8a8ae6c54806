# expect: 12:38: unknown feature FRONT of CYL (a cylinder has TOP, BOTTOM, SIDE, CENTER)
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components:
      - {name: BAR, type: cuboid, size: [0.2, 0.2, 0.62]}
      - name: CYL
        type: cylinder
        radius: 0.1
        length: 0.1
        constraints: ["(AGAINST (CYL FRONT) (BAR TOP))"]
