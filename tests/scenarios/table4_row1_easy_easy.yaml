# Table 4, row 1: easyMobility and easyIdVictims: fast, coarse planner, scan matching and
# mapping on, high distance weight, a single photo; Table 3's cell gives the weights.
name: table4_row1_easy_easy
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
duration_s: 10
expect:
  - {at_s: 2, param: max_speed, equals: highSpeed, rule: context.pl:108}
  - {at_s: 2, param: max_jog, equals: highJog, rule: context.pl:108}
  - {at_s: 2, param: motion_planner, equals: coarsePlanner, rule: context.pl:108}
  - {at_s: 2, param: scan_match, equals: 'on', rule: context.pl:108}
  - {at_s: 2, param: map_enabled, equals: 'true', rule: context.pl:108}
  - {at_s: 2, param: elevation_mapper, equals: 'on', rule: context.pl:108}
  - {at_s: 2, param: dist_weight, equals: highDistWeight, rule: context.pl:108}
  - {at_s: 2, param: multi_photo, equals: 'off', rule: context.pl:108}
  - {at_s: 2, param: mob_weight, equals: lowMobWeight, rule: context.pl:118}
  - {at_s: 2, param: vict_weight, equals: highVictWeight, rule: context.pl:118}
  - {at_s: 2, for_s: 8, param: go_to_comm, equals: 'false', rule: default}
