# expect: 6:1: invalid YAML
materials: {m: {density: 1}}
parts:
  - name: A
    components: [{name: X, type: cuboid, size: [1, 1, 1]}
