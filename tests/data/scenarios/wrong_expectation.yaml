# A scenario that must fail (exit 1): in an easy/easy room the speed is highSpeed, not lowSpeed.
name: wrong_expectation
grid:
  rows:
    - "##########"
    - "#........#"
    - "#........#"
    - "#........#"
    - "##########"
start: [2.5, 2.5, 0.0]
rules: ../../../prolog/rules/context.pl
duration_s: 4
expect:
  - {at_s: 2, param: max_speed, equals: highSpeed, rule: context.pl:108}
  - {at_s: 2, param: max_speed, equals: lowSpeed}
  - {at_s: 3, metric: battery, op: '<', value: 0.5}
