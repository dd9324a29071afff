# Table 3, row hardMobility: the exploration weights in each victims zone of a hardMobility
# area. A robot does not explore frontiers in hard mobility (§4.2's invalidate_frontier), so
# the hard area is where the robot starts: the corridor's first 12 m are hardMobility with
# easyIdVictims (x < 5 m), mediumIdVictims (5-8 m) and hardIdVictims (8-12 m); beyond, easy
# mobility leads to the frontiers. The robot crosses the three cells slowly on its way out.
# The true floor is flat: only the a priori zones differ.
name: table3_hard_mobility
grid:
  cell_m: 1.0
  rows:
    - "##########################################"
    - "#........#........#........#........#....#"
    - "#........................................#"
    - "#........................................#"
    - "##########################################"
  mobility:
    - "hhhhhhhhhhhheeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "hhhhhhhhhhhheeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "hhhhhhhhhhhheeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "hhhhhhhhhhhheeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "hhhhhhhhhhhheeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
  victims:
    - "eeeeemmmhhhheeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeemmmhhhheeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeemmmhhhheeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeemmmhhhheeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
    - "eeeeemmmhhhheeeeeeeeeeeeeeeeeeeeeeeeeeeeee"
start: [2.5, 2.5, 0.0]
rules: ../../prolog/rules/context.pl
duration_s: 150
seed: 1
expect:
  # Table 3, hardMobility x easyIdVictims: the robot starts in this zone.
  - {at_s: 2, param: mob_weight, equals: highMobWeight, rule: context.pl:132}
  - {at_s: 2, param: vict_weight, equals: lowVictWeight, rule: context.pl:132}
  # Table 3, hardMobility x mediumIdVictims and x hardIdVictims, crossed on the way out.
  - {at_s: 2, within_s: 148, param: mob_weight, equals: highMobWeight, rule: context.pl:134}
  - {at_s: 2, within_s: 148, param: vict_weight, equals: nullVictWeight, rule: context.pl:134}
  - {at_s: 2, within_s: 148, param: mob_weight, equals: highMobWeight, rule: context.pl:136}
  - {at_s: 2, within_s: 148, param: vict_weight, equals: nullVictWeight, rule: context.pl:136}
  # Out of the hard area: easy mobility, easy victims.
  - {at_s: 2, within_s: 148, param: vict_weight, equals: highVictWeight, rule: context.pl:118}
  - {at_s: 150, metric: alive, op: '==', value: true}
