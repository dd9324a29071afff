% Keeps state between cycles: refused at load (a cycle must depend on its snapshot only).
count(N) :- ( retract(seen(N0)) -> N is N0 + 1 ; N = 1 ), assertz(seen(N)).
if count(N), N > 1 then max_speed = mediumSpeed.
