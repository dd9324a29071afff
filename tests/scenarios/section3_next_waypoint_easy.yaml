# §3 of the paper: "if the next waypoint is in easy mobility, drive fast". The corridor's a
# priori mobility alternates medium and easy metre by metre (victims easy everywhere), so the
# robot is often in a medium cell (where no zone rule sets the speed) with its next waypoint in
# an easy cell: rule 114 gives highSpeed. In a medium cell with a medium next waypoint nothing
# decides and max_speed keeps its default.
name: section3_next_waypoint_easy
grid:
  cell_m: 1.0
  rows:
    - "##########################################"
    - "#........#........#........#........#....#"
    - "#........................................#"
    - "#........................................#"
    - "##########################################"
  mobility:
    - "mememememememememememememememememememememe"
    - "mememememememememememememememememememememe"
    - "mememememememememememememememememememememe"
    - "mememememememememememememememememememememe"
    - "mememememememememememememememememememememe"
  victims: e
start: [2.5, 2.5, 0.0]
rules: ../../prolog/rules/context.pl
duration_s: 90
expect:
  - {at_s: 2, within_s: 88, param: max_speed, equals: highSpeed, rule: context.pl:114}
  - {at_s: 2, within_s: 88, param: max_speed, equals: mediumSpeed, rule: default}
  # In an easy cell: Table 4 row 1 decides first.
  - {at_s: 2, within_s: 88, param: max_speed, equals: highSpeed, rule: context.pl:108}
