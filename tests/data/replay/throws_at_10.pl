% Raises from t = 10 s on (foo is not a number): those replayed cycles fail and keep the
% decisions of the last good cycle (t = 9 in mission_30s.jsonl).
if   now(T), T >= 10, X is foo + T, X > 0
then max_speed = highSpeed.
if   true
then max_speed = lowSpeed.
