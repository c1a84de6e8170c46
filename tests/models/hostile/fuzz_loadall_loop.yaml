# expect: error 3:1 a model file holds one YAML document
# exp-ct: bad_number.yaml:4:22: error: a parameter's value must be a number: '0.5m'
, home: 0.3}
  dependent:
    - [x, 0, 0]
constraints:
  - {distance: [A, P], lengthˆ l}
