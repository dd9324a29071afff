# Table 4, row 3 (a stalled robot: fine planner, exploration off), the stall's low speed, and
# §3's "just escaped a stall: medium speed". At 8 s the wheels jam for 12 s (a stall event: the
# true robot stops while its wheels turn); the navigator's stall monitor notices (no progress for
# 3 s), the snapshot's stall interval starts, the rules react. At 20 s the jam is over; once the
# robot is free and was stalled 5 s before, rule 102 gives mediumSpeed.
name: stall_rules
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
start: [3.5, 12.5, 0.0]
rules: ../../prolog/rules/context.pl
duration_s: 45
events:
  - {at_s: 8, type: stall, duration_s: 12}
expect:
  - {at_s: 7, metric: stalled, op: '==', value: false}
  - {at_s: 7, param: motion_planner, equals: coarsePlanner, rule: context.pl:108}
  - {at_s: 9, for_s: 10, metric: stalled, op: '==', value: true}
  # Table 4, row 3.
  - {at_s: 8, within_s: 8, param: motion_planner, equals: finePlanner, rule: context.pl:24}
  - {at_s: 8, within_s: 8, param: expl_enabled, equals: 'false', rule: context.pl:24}
  - {at_s: 8, within_s: 8, param: max_speed, equals: lowSpeed, rule: context.pl:28}
  - {at_s: 8, within_s: 8, param: max_jog, equals: lowJog, rule: context.pl:28}
  # The jam is over; §3: just escaped.
  - {at_s: 21, metric: stalled, op: '==', value: false}
  - {at_s: 20, within_s: 12, param: max_speed, equals: mediumSpeed, rule: context.pl:102}
  - {at_s: 45, metric: alive, op: '==', value: true}
  - {at_s: 45, metric: stalls, op: '>=', value: 1}
