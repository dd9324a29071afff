/*  A rule that never ends (prolog/tests/rule_language.plt): bounded by an inference limit. */

spin(N) :- N1 is N + 1, spin(N1).

if   spin(0)                                                   % @loops
then max_speed = lowSpeed.
