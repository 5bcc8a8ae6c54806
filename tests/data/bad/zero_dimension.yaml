# expect: 6:52: size y of X: expected a positive length, got zero
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components: [{name: X, type: cuboid, size: [1, 0, 1]}]
