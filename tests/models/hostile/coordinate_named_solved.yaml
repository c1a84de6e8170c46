# expect: error 12:14 this name is reserved in generated code
name: slider
description: one cart on a vertical rail driving a point on a horizontal line through one rod
parameters:
  - {name: l, value: 0.5, unit: m, doc: rod length}
  - {name: m, value: 2, unit: kg, doc: mass at P}
  - {name: g, value: 9.81, unit: m/s^2, doc: gravity}
coordinates:
  actuated:
    - {name: q, unit: m, home: 0.3}
  dependent:
    - {name: solved, unit: m, home: 0.4}
points:
  A: [0, 0, q]
  P: [solved, 0, 0]
constraints:
  - {distance: [A, P], length: l}
bodies:
  - {name: slider, point_mass: P, mass: m}
gravity: [0, 0, -g]
inverse_kinematics:
  branch: {q: +}
