# Table 3, row easyMobility: the exploration weights in each victims zone, as the robot
# drives down a 40 m corridor (longer than the laser's 20 m, so it has to) whose a priori map is
# easyMobility everywhere and, along x, easyIdVictims (x < 14 m), mediumIdVictims
# (14-28 m), hardIdVictims (x > 28 m). The true floor is flat: only the a priori zones differ.
# The deciding rule's line pins the cell (prolog/rules/context.pl, Table 3 block).
name: table3_easy_mobility
grid:
  cell_m: 1.0
  rows:
    - "##########################################"
    - "#........#........#........#........#....#"
    - "#........................................#"
    - "#........................................#"
    - "##########################################"
  mobility: e
  victims:
    - "eeeeeeeeeeeeeemmmmmmmmmmmmmmhhhhhhhhhhhhhh"
    - "eeeeeeeeeeeeeemmmmmmmmmmmmmmhhhhhhhhhhhhhh"
    - "eeeeeeeeeeeeeemmmmmmmmmmmmmmhhhhhhhhhhhhhh"
    - "eeeeeeeeeeeeeemmmmmmmmmmmmmmhhhhhhhhhhhhhh"
    - "eeeeeeeeeeeeeemmmmmmmmmmmmmmhhhhhhhhhhhhhh"
start: [2.5, 2.5, 0.0]
rules: ../../prolog/rules/context.pl
duration_s: 150
seed: 1
expect:
  # Table 3, easyMobility x easyIdVictims: the robot starts in this zone.
  - {at_s: 2, param: mob_weight, equals: lowMobWeight, rule: context.pl:118}
  - {at_s: 2, param: vict_weight, equals: highVictWeight, rule: context.pl:118}
  # Table 3, easyMobility x mediumIdVictims: reached by driving down the corridor.
  - {at_s: 2, within_s: 148, param: mob_weight, equals: highMobWeight, rule: context.pl:120}
  - {at_s: 2, within_s: 148, param: vict_weight, equals: highVictWeight, rule: context.pl:120}
  # Table 3, easyMobility x hardIdVictims: reached by driving down the corridor.
  - {at_s: 2, within_s: 148, param: mob_weight, equals: highMobWeight, rule: context.pl:122}
  - {at_s: 2, within_s: 148, param: vict_weight, equals: medVictWeight, rule: context.pl:122}
  # The robot got to the far (hardIdVictims) end: it drove, and it survived.
  - {at_s: 150, metric: distance_m, op: '>', value: 25}
  - {at_s: 150, metric: alive, op: '==', value: true}
