grid:
  rows: ["#####", "#...#", "#####"]
start: [1.5, 1.5]
duration_s: 5
expect:
  - {at_s: 1, param: max_speed, equals: warpSpeed}
