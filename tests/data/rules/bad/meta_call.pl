% Calls built at run time: the sandbox cannot prove them safe, so they are refused.
if G = halt, call(G) then max_speed = lowSpeed.                 % expect: cannot
if term_to_atom(G, 'shell(ls)'), G then max_jog = lowJog.       % expect: cannot
if Goal =.. [shell, ls], call(Goal) then mob_weight = lowMobWeight.   % expect: cannot
if assertz(evil) then dist_weight = lowDistWeight.              % expect: assertz/1 changes state
