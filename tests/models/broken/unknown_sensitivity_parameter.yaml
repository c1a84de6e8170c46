# expect: unknown_sensitivity_parameter.yaml:16:27: error: sensitivities of forward_kinematics name an unknown parameter: 'length'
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
  forward_kinematics: [l, length]
