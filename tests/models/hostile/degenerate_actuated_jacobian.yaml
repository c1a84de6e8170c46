# expect: error 21:5 cannot compile this model (a division by zero in the kernel
name: twin
description: two carts that only ever act through their sum, so Γ_ind is singular everywhere
parameters:
  - {name: l, value: 0.5, unit: m, doc: rod length}
  - {name: m, value: 2, unit: kg, doc: mass at P}
  - {name: g, value: 9.81, unit: m/s^2, doc: gravity}
coordinates:
  actuated:
    - {name: q1, unit: m, home: 0.15}
    - {name: q2, unit: m, home: 0.15}
  dependent:
    - {name: x, unit: m, home: 0.4}
    - {name: y, unit: m, home: 0.4}
points:
  A: [0, 0, q1 + q2]
  P: [x, 0, 0]
  B: [0, 0, q1 + q2]
  R: [0, y, 0]
constraints:
  - {distance: [A, P], length: l}
  - {distance: [B, R], length: l}
bodies:
  - {name: slider, point_mass: P, mass: m}
gravity: [0, 0, -g]
