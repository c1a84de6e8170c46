# expect: unknown_sensitivity_kernel.yaml:16:3: error: sensitivities names an unknown kernel: 'forward_kinematic'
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
sensitivities:
  forward_kinematic: [l]
