# §3 of the paper: "if the next waypoint of the plan is in hard mobility, slow down". The
# corridor's a priori mobility is easy except a hard band at x = 16-24 m; the true floor is flat.
# Driving down the corridor the robot plans through the band: before it gets there its next
# waypoint is in hard mobility, and rule 48 (not the zone's rules) gives lowSpeed.
name: section3_next_waypoint_hard
grid:
  cell_m: 1.0
  rows:
    - "##########################################"
    - "#........#........#........#........#....#"
    - "#........................................#"
    - "#........................................#"
    - "##########################################"
  mobility:
    - "eeeeeeeeeeeeeeeehhhhhhhheeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeehhhhhhhheeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeehhhhhhhheeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeehhhhhhhheeeeeeeeeeeeeeeeee"
    - "eeeeeeeeeeeeeeeehhhhhhhheeeeeeeeeeeeeeeeee"
  victims: e
start: [2.5, 2.5, 0.0]
rules: ../../prolog/rules/context.pl
duration_s: 120
expect:
  # In easy/easy with an easy next waypoint: Table 4 row 1's highSpeed.
  - {at_s: 2, param: max_speed, equals: highSpeed, rule: context.pl:108}
  # The next waypoint is in the hard band: lowSpeed by the §3 rule.
  - {at_s: 2, within_s: 118, param: max_speed, equals: lowSpeed, rule: context.pl:48}
  - {at_s: 120, metric: distance_m, op: '>', value: 20}
