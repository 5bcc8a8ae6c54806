# expect: 8:9: hole HOLE is larger than its host BOX: along the host's z axis
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components:
      - {name: BOX, type: cuboid, size: [1, 1, 1]}
      - {name: HOLE, type: cylinder-hole, radius: 0.2, length: 1.5, link: {to: BOX}}
