% Parameters and values the schema does not know (prolog/lib/schema.pl).
if true then top_speed = highSpeed.                             % expect: unknown parameter top_speed
if true then max_speed = warpSpeed.                             % expect: warpSpeed is not a value of max_speed
if true then [max_jog = lowJog, scan_match = maybe].            % expect: maybe is not a value of scan_match
if true then max_speed = Speed.                                 % expect: max_speed
