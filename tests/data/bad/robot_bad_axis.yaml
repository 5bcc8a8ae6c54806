# expect: 5:3: unknown axis 'w' (expected x, y, z, rx, ry, rz, g, vrx, vry, vrz or vg)
lama: robot
name: broken
axes:
  w: {travel: [0, 1], speed: 1, accel: 1}
