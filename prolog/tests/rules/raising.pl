/*  A rule that raises at evaluation time (prolog/tests/rule_language.plt): it lints clean, but
    dividing by zero is an evaluation error.
*/

if   now(T), Rate is T / 0, Rate > 1                           % @raises
then max_speed = lowSpeed.
