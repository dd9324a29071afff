# §4.2's battery rule: below 20 % the robot goes back to a communication point to report.
# At 10 s the battery drops to 15 % (a battery_drop event); the next cycle decides
# go_to_comm = true and the robot drives to the station `C` (bottom right, 3 m of range).
name: battery_rule
grid:
  cell_m: 1.0
  rows:
    - "##############################"
    - "#............#...............#"
    - "#............#...............#"
    - "#............#......#........#"
    - "#............#......#........#"
    - "#...................#........#"
    - "#...................#........#"
    - "#............#......#........#"
    - "######..######......######..##"
    - "#............#...............#"
    - "#............#...............#"
    - "#............................#"
    - "#............#...............#"
    - "#............#.............C.#"
    - "#............#...............#"
    - "##############################"
  mobility: e
  victims: e
  comm_range_m: 3
start: [3.5, 12.5, 0.0]
rules: ../../prolog/rules/context.pl
duration_s: 150
events:
  - {at_s: 10, type: battery_drop, to: 0.15}
expect:
  - {at_s: 9, param: go_to_comm, equals: 'false', rule: default}
  - {at_s: 9, metric: battery, op: '>', value: 0.9}
  - {at_s: 5, metric: in_comm, op: '==', value: false}
  - {at_s: 11, param: go_to_comm, equals: 'true', rule: context.pl:42}
  - {at_s: 11, metric: battery, op: '<', value: 0.2}
  - {at_s: 11, for_s: 100, param: go_to_comm, equals: 'true', rule: context.pl:42}
  - {at_s: 11, within_s: 139, metric: in_comm, op: '==', value: true}
