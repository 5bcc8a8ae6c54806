# expect: 6:34: unknown primitive type 'sphere'
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components: [{name: X, type: sphere, radius: 1}]
