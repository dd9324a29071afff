/*  A rule that passes a function an argument of the wrong type (prolog/tests/rule_language.plt):
    batteryLevel/1 takes a time, so evaluating it raises a type error.
*/

if   batteryLevel(soon) < 0.2                                  % @bad_argument
then go_to_comm = true.
