% Helper clauses for another module: refused, and never asserted there. Such a clause would
% outlive the rule module that a reload drops, its body still running in the freed module:
% fuzz_rules found libswipl crashing on the second load of a file holding one
% (docs/reliability.md, "Findings and fixes").
other:helper(X) :- X > 1.          % expect: a rule file defines its own predicates only
user:portray(_) :- true.           % expect: found a clause for user:portray/1

if   now(T), T > 1
then max_speed = lowSpeed.
