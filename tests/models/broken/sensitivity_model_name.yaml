# expect: sensitivity_model_name.yaml:2:7: error: this name is taken by a kernel or by the generated code: 'forward_kinematics_sensitivity'
name: forward_kinematics_sensitivity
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
