# expect: 10:17: length of X: expected a positive length, got a negative value
materials: {m: {density: 1}}
parts:
  - name: A
    material: m
    components:
      - name: X
        type: cylinder
        radius: 0.5
        length: -2
