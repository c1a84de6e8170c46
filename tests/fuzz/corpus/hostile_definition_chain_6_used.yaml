# expect: error 19:8 an expression has a polynomial degree of at most 32 with its definitio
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
definitions:
  d1: "(x+q)*(x-q)"
  d2: "(d1+x)*(d1-q)"
  d3: "(d2+x)*(d2-q)"
  d4: "(d3+x)*(d3-q)"
  d5: "(d4+x)*(d4-q)"
  d6: "(d5+x)*(d5-q)"
points:
  A: [0, 0, q]
  P: [x, 0, "d6/1000"]
constraints:
  - {distance: [A, P], length: l}
bodies:
  - {name: slider, point_mass: P, mass: m}
gravity: [0, 0, -g]
inverse_kinematics:
  branch: {q: +}
