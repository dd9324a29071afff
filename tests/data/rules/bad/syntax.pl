% Syntax errors: each is reported at its line and reading goes on with the next clause.
if true then max_speed = lowSpeed                               % expect: syntax error
if true then max_jog = lowJog.
if (true then max_jog = highJog.                                % expect: syntax error
if true then mob_weight = 'lowMobWeight.                        % expect: unterminated quoted
if true then dist_weight = lowDistWeight.
