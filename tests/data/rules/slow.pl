% Slow per inference (big-integer powers): only the wall-clock backstop stops it in time.
slow(N) :- N > 0, _ is 3^60000, M is N - 1, slow(M).
if slow(100000000) then max_speed = highSpeed.
