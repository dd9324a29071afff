% A variable as a rule's condition (found by fuzz_rules): refused at its line, at once. The
% shadowing check once unified it with (A, B) without end and ran out of stack after seconds.
if   Anything                        % expect: cannot prove a call safe
then [max_speed = lowSpeed].

if   now(T), robotStalled(T - 5), \+ robotStalled(T)
then max_speed = mediumSpeed.
