# expect: wrong_constraint_count.yaml:14:3: error: the number of closure equations (2) must equal the number of dependent coordinates (1)
name: slider
parameters:
  - {name: l, value: 0.5, unit: m}
coordinates:
  actuated:
    - {name: q, home: 0.3}
  dependent:
    - {name: x, home: 0.4}
points:
  A: [0, 0, q]
  P: [x, 0, 0]
constraints:
  - {distance: [A, P], length: l}
  - {distance: [A, P], length: 2*l}
