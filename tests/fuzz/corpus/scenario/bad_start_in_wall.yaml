grid:
  rows: ["#####", "#...#", "#####"]
start: [0.5, 0.5]
expect:
  - {at_s: 1, metric: alive, op: '==', value: true}
