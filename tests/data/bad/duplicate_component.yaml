# expect: 8:16: duplicate component name BAR in part A (also defined at
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components:
      - {name: BAR, type: cuboid, size: [1, 1, 1]}
      - {name: BAR, type: cuboid, size: [1, 1, 1], link: {to: BAR}}
