% Raises only after t = 100 s.
if now(T), T > 100, X is foo + T, X > 0 then max_speed = highSpeed.
if true then max_speed = lowSpeed.
