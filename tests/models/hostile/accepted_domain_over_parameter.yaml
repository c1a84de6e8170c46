# expect: accepted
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
    - {name: x, unit: m, home: 0.4}
points:
  A: [0, 0, q]
  P: [x, 0, 0]
constraints:
  - {distance: [A, P], length: l}
bodies:
  - {name: slider, point_mass: P, mass: m}
gravity: [0, 0, -g]
forward_kinematics:
  initial_guess: {x: "sqrt(l^2 - q^2) + asin(q/l)/1000"}
inverse_kinematics:
  branch: {q: +}
