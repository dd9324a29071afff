# Table 4, row 2: hardMobility and hardIdVictims: slow, fine planner, no scan matching and no
# mapping (a tilting robot corrupts the laser), elevation mapping on, low distance weight,
# several photos; Table 3's cell gives the weights. The speed is lowSpeed whichever rule says it
# first (the §3 next-waypoint rule, line 48, precedes the zone's).
name: table4_row2_hard_hard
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
  mobility: h
  victims: h
start: [3.5, 12.5, 0.0]
rules: ../../prolog/rules/context.pl
duration_s: 10
expect:
  - {at_s: 2, for_s: 8, param: max_speed, equals: lowSpeed}
  - {at_s: 2, param: max_jog, equals: lowJog, rule: context.pl:86}
  - {at_s: 2, param: motion_planner, equals: finePlanner, rule: context.pl:86}
  - {at_s: 2, param: scan_match, equals: 'off', rule: context.pl:86}
  - {at_s: 2, param: map_enabled, equals: 'false', rule: context.pl:86}
  - {at_s: 2, param: elevation_mapper, equals: 'on', rule: context.pl:86}
  - {at_s: 2, param: dist_weight, equals: lowDistWeight, rule: context.pl:86}
  - {at_s: 2, param: multi_photo, equals: 'on', rule: context.pl:86}
  - {at_s: 2, param: mob_weight, equals: highMobWeight, rule: context.pl:136}
  - {at_s: 2, param: vict_weight, equals: nullVictWeight, rule: context.pl:136}
