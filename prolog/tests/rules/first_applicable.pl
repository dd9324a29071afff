/*  First applicable, per parameter, in file order (prolog/tests/rule_language.plt).
    The tests find each rule's line (where its 'if' is) by the marker comment on it.
*/

if   mobility(robotPos) == hardMobility                        % @hard_slow
then max_speed = lowSpeed.

if   mobility(robotPos) \== unknown                            % @known_fast
then max_speed = highSpeed.

% Decides max_speed only where no rule above did; is still the first rule for dist_weight.
if   victims(robotPos) == hardIdVictims                        % @hard_victims
then [max_speed = lowSpeed, dist_weight = lowDistWeight].

% Decides max_jog for every snapshot, and max_speed only where no rule above did.
if   true                                                      % @fallback
then [max_speed = mediumSpeed, max_jog = highJog].
