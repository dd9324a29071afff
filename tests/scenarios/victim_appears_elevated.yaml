# A victim appears during the mission (victim_appears event), 1.2 m above the ground, in the
# corridor the robot is about to drive down: it is detected, and §4.2's elevated-victim rule
# (line 58) asks for a panoramic snapshot from a distance.
name: victim_appears_elevated
grid:
  cell_m: 1.0
  rows:
    - "##########################################"
    - "#........#........#........#........#....#"
    - "#........................................#"
    - "#........................................#"
    - "##########################################"
  mobility: e
  victims: e
start: [2.5, 2.5, 0.0]
rules: ../../prolog/rules/context.pl
duration_s: 90
events:
  - {at_s: 5, type: victim_appears, pos: [14.5, 2.5], z: 1.2}
expect:
  - {at_s: 4, metric: victims_detected, op: '==', value: 0}
  - {at_s: 5, within_s: 85, metric: victims_detected, op: '>=', value: 1}
  - {at_s: 5, within_s: 85, param: increase_snap_distance, equals: 'true', rule: context.pl:58}
