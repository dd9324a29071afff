grid:
  rows: ["#####", "#...#", "#####"]
start: [1.5, 1.5]
duration_s: 5
events:
  - {at_s: 1, type: meteor_strike}
expect:
  - {at_s: 1, metric: alive, op: '==', value: true}
