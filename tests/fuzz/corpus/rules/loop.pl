% A runaway rule: a loop without end.
spin(X) :- spin(X).
if true then max_jog = highJog.
if spin(1) then max_speed = highSpeed.
