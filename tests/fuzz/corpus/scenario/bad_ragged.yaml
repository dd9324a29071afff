grid:
  rows:
    - "#####"
    - "#...#"
    - "####"
start: [1.5, 1.5]
expect:
  - {at_s: 1, metric: alive, op: '==', value: true}
