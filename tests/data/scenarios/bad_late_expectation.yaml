grid:
  rows: ["#####", "#...#", "#####"]
start: [1.5, 1.5]
duration_s: 5
expect:
  - {at_s: 4, for_s: 3, metric: alive, op: '==', value: true}
