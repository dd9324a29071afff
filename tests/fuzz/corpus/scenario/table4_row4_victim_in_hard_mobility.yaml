# Table 4, row 4: the victim at hand is in hard mobility and the robot is not: photograph it
# from where the robot is, without entering (increase_snap_distance, the paper's
# INCREASE_SNAP_RADIUS). A victim `V` lies in a 4 m x 4 m patch that the a priori map marks
# hardMobility, a few metres ahead of the robot.
name: table4_row4_victim_in_hard_mobility
grid:
  cell_m: 1.0
  rows:
    - "##############################"
    - "#............#...............#"
    - "#............#...............#"
    - "#............#......#........#"
    - "#............#......#........#"
    - "#.........V.........#........#"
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
  mobility:
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeehhhheeeeeeeeeeeeeeeeee"
    - "eeeeeeeehhhheeeeeeeeeeeeeeeeee"
    - "eeeeeeeehhhheeeeeeeeeeeeeeeeee"
    - "eeeeeeeehhhheeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
  victims: e
start: [3.5, 10.5, 0.0]
rules: ../../prolog/rules/context.pl
duration_s: 60
expect:
  - {at_s: 1, param: increase_snap_distance, equals: 'false', rule: default}
  - {at_s: 1, within_s: 59, metric: victims_detected, op: '>=', value: 1}
  - {at_s: 1, within_s: 59, param: increase_snap_distance, equals: 'true', rule: context.pl:63}
