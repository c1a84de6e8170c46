# expect: ungrouped_body.yaml:17:5: error: every body needs a group once one body has one: 'cart'
name: slider
parameters:
  - {name: l, value: 0.5, unit: m}
  - {name: m, value: 2, unit: kg}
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
bodies:
  - {name: cart, point_mass: A, mass: m}
  - {name: slider, point_mass: P, mass: m, group: load}
