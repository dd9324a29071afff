% Raises a type error at evaluation: foo is not a number.
if true then max_jog = highJog.
if X is foo + 1, X > 0 then max_speed = highSpeed.
