/*  A rule file with one error of each kind (prolog/tests/rule_language.plt).
    The tests find each error's line by the marker comment on the line where its term starts.
*/

if   true                                                      % @unknown_parameter
then speed = highSpeed.

if   true                                                      % @unknown_value
then max_speed = ludicrousSpeed.

:- initialization(halt).                                       % @refused_directive

if   undefinedThing(robotPos)                                  % @undefined_predicate
then max_jog = lowJog.

if   holeAhead
then map_enabled = false.

if   holeAhead                                                 % @shadowed
then map_enabled = true.

if   shell('true')                                             % @sandbox
then elevation_mapper = off.
