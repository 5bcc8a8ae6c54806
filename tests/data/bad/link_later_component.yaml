# expect: 8:79: component CYL is defined later in A; list it before HOLE
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components:
      - {name: BAR, type: cuboid, size: [1, 1, 1]}
      - {name: HOLE, type: cylinder-hole, radius: 0.05, length: 1, link: {to: CYL}}
      - {name: CYL, type: cylinder, radius: 0.1, length: 1, link: {to: BAR}}
