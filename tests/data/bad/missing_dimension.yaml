# expect: 7:9: component X: missing key 'length'
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components:
      - name: X
        type: cylinder
        radius: 0.5
