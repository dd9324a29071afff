/*  The rule language of ctxsar: reading, compiling, validating and evaluating rule files.

    A rule file holds rules in the paper's form

        if   mobility(robotPos) == hardMobility, victims(robotPos) == hardIdVictims
        then [max_speed = lowSpeed, max_jog = lowJog, motion_planner = finePlanner].

    helper clauses (ordinary Prolog clauses, in whose bodies the function notation works too)
    and a few allowed directives. A file is read term by term with read_term/3: nothing in it is
    executed while it is loaded. Each version of a file is compiled into a fresh module; the
    caller switches to it only when it loaded without errors (docs/rules.md).

    Evaluation is "first applicable": for each parameter, the first rule in file order whose
    condition holds decides its value; a parameter no rule decides keeps the schema's default.

    This library is loaded by the C++ bridge (src/context/prolog/), which also defines the
    functions (mobility/2, victims/2, ...) as foreign predicates in module ctxsar_fn.
*/
:- module(ctxsar_rules,
          [ load_rule_file/3,          % +File, -Module, -Diagnostics
            load_rule_file/4,          % +File, +Options, -Module, -Diagnostics
            drop_rule_module/1,        % +Module
            cycle/3,                   % +Module, +Why, -Decisions
            frontier_cycle/4,          % +Module, +Why, +FrontierIds, -Decisions
            bounded_call/3,            % :Goal, +InferenceLimit, +Token
            fast_cycle/4,              % +Module, +FrontierIds, -Decisions, -FrontierDecisions
            code_cycle/4,              % +Module, +FrontierIds, -Codes, -FrontierCodes
            code_frontier_cycle/3,     % +Module, +FrontierIds, -FrontierCodes
            fast_frontier_cycle/3,     % +Module, +FrontierIds, -FrontierDecisions
            explain_cycle_error/6,     % +Module, +Error, +Limit, +FrontierIds, -Kind, -Line
            explain_cycle_error/7,     % ... and +Token for the wall-clock watchdog
            exception_message/2,       % +Error, -Message
            ask/4,                     % +GoalText, +Max, +Limit, -Solutions
            function/2                 % ?Name, ?Arity
          ]).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(sandbox)).
:- use_module(schema).
:- use_module(tcd).

:- meta_predicate bounded_call(0, +, +).

%   The reading syntax: these operators exist only for read_term/3 in module ctxsar_syntax,
%   never globally.
:- op(1180, fx,  ctxsar_syntax:(if)).
:- op(1170, xfx, ctxsar_syntax:(then)).
:- op(1100, xfy, ctxsar_syntax:(or)).
:- op(1000, xfy, ctxsar_syntax:(and)).
:- op(900,  fy,  ctxsar_syntax:(not)).
%   The same operators, local to this module, for the clauses below.
:- op(1180, fx,  (if)).
:- op(1170, xfx, (then)).
:- op(1100, xfy, (or)).
:- op(1000, xfy, (and)).
%   Table 4 writes "!=". In Prolog "!" is a solo character, so "!=" cannot be an operator:
%   the reader turns every "!=" outside quotes and comments into "\==" before parsing
%   (same lines, so positions in messages stay right).

%!  function(?Name, ?Arity) is nondet.
%   The functions of DESIGN §2 that may appear inside comparisons: Name/Arity is written in a
%   rule, Name/(Arity+1) is the relation called, the value being the last argument.
function(mobility, 1).
function(victims, 1).
function(batteryLevel, 1).
function(victimElevation, 1).
function(detectedVictimPos, 1).
function(frontierPos, 1).

%   The relations of ctxsar_fn that rules may call (foreign, plus frontier/1 below).
relation(mobility/2).
relation(victims/2).
relation(batteryLevel/2).
relation(robotStalled/0).
relation(robotStalled/1).
relation(now/1).
relation(robotPose/2).
relation(plan/2).
relation(detectedVictim/1).
relation(detectedVictimPos/2).
relation(victimElevation/2).
relation(currentVictim/1).
relation(smallRamp/0).
relation(bigRamp/0).
relation(holeAhead/0).
relation(critical/1).
relation(frontier/1).
relation(frontierPos/2).

%   frontier(-F): the frontier being evaluated, when a parameter is asked per frontier.
ctxsar_fn:frontier(F) :-
    nb_current(ctxsar_frontier, F0),
    integer(F0),
    F = F0.

%   The functions are pure reads of an immutable snapshot: safe for library(sandbox).
sandbox:safe_primitive(ctxsar_fn:mobility(_, _)).
sandbox:safe_primitive(ctxsar_fn:victims(_, _)).
sandbox:safe_primitive(ctxsar_fn:batteryLevel(_, _)).
sandbox:safe_primitive(ctxsar_fn:robotStalled).
sandbox:safe_primitive(ctxsar_fn:robotStalled(_)).
sandbox:safe_primitive(ctxsar_fn:now(_)).
sandbox:safe_primitive(ctxsar_fn:robotPose(_, _)).
sandbox:safe_primitive(ctxsar_fn:plan(_, _)).
sandbox:safe_primitive(ctxsar_fn:detectedVictim(_)).
sandbox:safe_primitive(ctxsar_fn:detectedVictimPos(_, _)).
sandbox:safe_primitive(ctxsar_fn:victimElevation(_, _)).
sandbox:safe_primitive(ctxsar_fn:currentVictim(_)).
sandbox:safe_primitive(ctxsar_fn:smallRamp).
sandbox:safe_primitive(ctxsar_fn:bigRamp).
sandbox:safe_primitive(ctxsar_fn:holeAhead).
sandbox:safe_primitive(ctxsar_fn:critical(_)).
sandbox:safe_primitive(ctxsar_fn:frontierPos(_, _)).
sandbox:safe_global_variable(ctxsar_frontier).

%!  allowed_directive(+Directive) is semidet.
%   The short allow-list of directives a rule file may hold. Everything else is an error.
allowed_directive(function(_)).
allowed_directive(discontiguous(_)).
allowed_directive(use_module(library(Lib))) :- allowed_library(Lib).

allowed_library(lists).
allowed_library(apply).
allowed_library(aggregate).
allowed_library(pairs).

		 /*******************************
		 *            LOADING           *
		 *******************************/

%!  load_rule_file(+File, -Module, -Diagnostics) is det.
%   Reads and compiles File into a fresh module. Diagnostics is a list of
%   diag(Severity, Line, Message) sorted by line, Severity error or warning, Message a string.
%   The caller must use Module only when no diagnostic is an error, and must drop it otherwise.
load_rule_file(File, M, Diags) :-
    load_rule_file(File, [], M, Diags).

%!  load_rule_file(+File, +Options, -Module, -Diagnostics) is det.
%   As load_rule_file/3. Options: trusted(true) lifts the restrictions on what rules may call
%   (library(sandbox), blocking and state-changing calls): for rule files whose author is
%   trusted like the robot's own code. The file is still read term by term, and its directives
%   are still limited to the allow-list: trusting a file never executes it while loading.
load_rule_file(File, Options, M, Diags) :-
    (   memberchk(trusted(true), Options) -> Trusted = true ; Trusted = false ),
    new_rule_module(File, M),
    catch(( check_file_size(File),
            read_file_to_codes(File, Codes0, []),
            bang_equal(Codes0, Codes),
            setup_call_cleanup(
                open_codes_stream(Codes, S),
                read_terms(S, M, File, Items),
                close(S)) ),
          E,
          ( (   E = ctxsar_error(Msg) -> true ; message_string(E, Msg) ),
            Items = [item(0, error(Msg))] )),
    compile_items(Items, M, Trusted, Diags0),
    msort(Diags0, Sorted),
    maplist(diag_of, Sorted, Diags).

diag_of(d(Line, Sev, Msg), diag(Sev, Line, Msg)).

%   A rule file is read into memory whole: one far larger than any rule set (the shipped
%   context.pl is 7 kB) is refused before reading, so that a wrong path (a log, a map image)
%   cannot exhaust Prolog's stacks.
max_rule_file_bytes(4000000).

check_file_size(File) :-
    max_rule_file_bytes(Max),
    (   exists_file(File), size_file(File, Size), Size > Max
    ->  format(string(Msg), "the file is ~D bytes; a rule file may hold at most ~D bytes", [Size, Max]),
        throw(ctxsar_error(Msg))
    ;   true
    ).

new_rule_module(File, M) :-
    flag(ctxsar_rule_module, N, N+1),
    format(atom(M), 'ctxsar_rules_~d', [N]),
    set_module(M:base(system)),
    set_module(M:class(temporary)),
    add_import_module(M, ctxsar_fn, end),
    dynamic(M:'$ctxsar_rule'/5),
    dynamic(M:'$ctxsar_code'/3),
    assertz(M:'$ctxsar_file'(File)).

%!  drop_rule_module(+Module) is det.
%   Removes a rule module (a module that failed validation, or one replaced by a reload and no
%   longer queried): its clauses, then the module itself. Rule modules are created temporary
%   (new_rule_module/2), which lets '$destroy_module'/1 free them, as in_temporary_module/3
%   does; without it every reload left ~10-30 kB of procedures behind (the soak test,
%   docs/reliability.md). If destroying raises, the emptied module stays until the process ends.
drop_rule_module(M) :-
    forall(( current_predicate(M:Name/Arity),
             functor(H, Name, Arity),
             \+ predicate_property(M:H, imported_from(_)) ),
           abolish_clauses(M:H)),
    catch('$destroy_module'(M), _, true).

abolish_clauses(M:H) :-
    (   predicate_property(M:H, dynamic)
    ->  retractall(M:H)
    ;   catch(abolish(M:H), _, true)
    ).

%   bang_equal(+Codes, -Codes1): "!=" outside quoted text and comments becomes "\==".
bang_equal(Codes, Out) :- be(Codes, code, Out).

be([], _, []).
be([0'!, 0'=|T], code, [0'\\, 0'=, 0'=|R]) :- !, be(T, code, R).
be([0'0, 0''', C|T], code, [0'0, 0''', C|R]) :- !, be(T, code, R).
be([Q|T], code, [Q|R]) :- quote_code(Q), !, be(T, quote(Q), R).
be([0'%|T], code, [0'%|R]) :- !, be(T, line, R).
be([0'/, 0'*|T], code, [0'/, 0'*|R]) :- !, be(T, block, R).
be([C|T], code, [C|R]) :- !, be(T, code, R).
be([0'\\, C|T], quote(Q), [0'\\, C|R]) :- !, be(T, quote(Q), R).
be([Q|T], quote(Q), [Q|R]) :- !, be(T, code, R).
be([C|T], quote(Q), [C|R]) :- !, be(T, quote(Q), R).
be([0'\n|T], line, [0'\n|R]) :- !, be(T, code, R).
be([C|T], line, [C|R]) :- !, be(T, line, R).
be([0'*, 0'/|T], block, [0'*, 0'/|R]) :- !, be(T, code, R).
be([C|T], block, [C|R]) :- be(T, block, R).

quote_code(0''').
quote_code(0'").
quote_code(0'`).

read_terms(S, M, File, Items) :-
    catch(read_term(S, T, [ syntax_errors(error), module(ctxsar_syntax),
                            term_position(P), variable_names(Vs), singletons(Ss) ]),
          E, true),
    (   nonvar(E)
    ->  syntax_item(E, Item),
        Items = [Item|Rest],
        (   E = error(syntax_error(_), _)
        ->  read_terms(S, M, File, Rest)
        ;   Rest = []                        % an I/O error: stop reading
        )
    ;   T == end_of_file
    ->  Items = []
    ;   stream_position_data(line_count, P, Line),
        Items = [item(Line, term(T, Vs, Ss))|Rest],
        read_terms(S, M, File, Rest)
    ).

syntax_item(error(syntax_error(What), Ctx), item(Line, error(Msg))) :-
    !,
    (   Ctx = file(_, Line, _, _) -> true
    ;   Ctx = stream(_, Line, _, _) -> true
    ;   Line = 0
    ),
    syntax_message(What, Text),
    format(string(Msg), "syntax error: ~w", [Text]).
syntax_item(E, item(0, error(Msg))) :-
    message_string(E, Msg).

syntax_message(operator_expected, "operator expected (a missing comma, or an unknown operator?)") :- !.
syntax_message(end_of_clause, "unexpected end of clause") :- !.
syntax_message(end_of_clause_expected, "end of clause expected (a missing full stop?)") :- !.
syntax_message(end_of_file, "unexpected end of file (a missing full stop after the last clause?)") :- !.
syntax_message(end_of_file_in_quoted(Q), Text) :- !,
    format(string(Text), "unterminated quoted text: the ~w opened in this clause is never closed", [Q]).
syntax_message(What, Text) :- format(string(Text), "~w", [What]).

message_string(E, Msg) :-
    catch(message_to_codes(E, Msg), _, fail), !.
message_string(E, Msg) :-
    format(string(Msg), "~q", [E]).

message_to_codes(E, Msg) :-
    '$messages':translate_message(E, Lines, []),
    with_output_to(string(Msg0), print_message_lines(current_output, '', Lines)),
    split_string(Msg0, "", "\n ", [Msg]).

		 /*******************************
		 *           COMPILING          *
		 *******************************/

%   compile_items(+Items, +M, +Trusted, -Diags)
%   Items in file order. Rules are collected first, helpers asserted first (so that the
%   undefined-predicate check sees all of them), then rules asserted in file order.
compile_items(Items, M, Trusted, Diags) :-
    foldl(classify(M), Items, s([], [], []), s(RulesR, HelpersR, Diags0)),
    reverse(RulesR, Rules),
    reverse(HelpersR, Helpers),
    maplist(assert_helper(M), Helpers),
    foldl(check_rule, Rules, shadow([], []), shadow(_, ShadowDiags)),
    collect_rule_diags(Rules, RuleDiags0),
    append(RuleDiags0, ShadowDiags, RuleDiags),
    maplist(assert_rule(M), Rules),
    %   Static code runs faster than dynamic clauses (no logical-update-view checks).
    (   predicate_property(M:'$ctxsar_rule'(_, _, _, _, _), number_of_clauses(N)), N > 0
    ->  compile_predicates([M:'$ctxsar_rule'/5, M:'$ctxsar_code'/3])
    ;   true                                 % no rules: keep it dynamic, so calls just fail
    ),
    generate_cycle(M, Helpers),
    helper_diags(M, Helpers, HelperDiags),
    (   Trusted == true
    ->  SafetyDiags = []
    ;   safety_diags(M, Rules, Helpers, SafetyDiags)
    ),
    append([Diags0, RuleDiags, HelperDiags, SafetyDiags], Diags).

classify(_, item(Line, error(Msg)), s(R, H, D), s(R, H, [d(Line, error, Msg)|D])) :- !.
classify(M, item(Line, term(T, Vs, Ss)), S0, S) :-
    classify_term(T, Line, Vs, Ss, M, S0, S).

classify_term(T, Line, _, _, _, s(R, H, D), s(R, H, [d(Line, error, "a variable is not a rule or a clause")|D])) :-
    var(T), !.
classify_term((:- Dir), Line, _, _, M, s(R, H, D0), s(R, H, D)) :- !,
    directive(Dir, Line, M, D0, D).
classify_term((if Cond then Assigns), Line, Vs, Ss, _M, s(R, H, D0), s([Rule|R], H, D)) :- !,
    Rule = rule(Line, Cond, Assigns, Vs, Diags),
    rule_diags(Line, Cond, Assigns, Vs, Ss, Diags),
    D = D0.
classify_term((if _), Line, _, _, _, s(R, H, D), s(R, H, [d(Line, error, "expected 'if Condition then Assignments': 'then' is missing")|D])) :- !.
classify_term((_ then _), Line, _, _, _, s(R, H, D), s(R, H, [d(Line, error, "expected 'if Condition then Assignments': 'if' is missing")|D])) :- !.
classify_term((A = B), Line, _, _, _, s(R, H, D), s(R, H, [d(Line, error, Msg)|D])) :- !,
    format(string(Msg), "a bare assignment is not a rule: write 'if true then ~q = ~q'", [A, B]).
classify_term(Clause, Line, Vs, Ss, M, s(R, H, D0), s(R, [helper(Line, Head, Body)|H], D)) :-
    clause_parts(Clause, Head, Body),
    helper_head_diags(Head, Line, M, HD),
    singleton_diags(Ss, Line, SD),
    append([HD, SD, D0], D),
    ignore(Vs = _).

clause_parts((Head :- Body), Head, Body) :- !.
clause_parts(Head, Head, true).

helper_head_diags(Module:Head, Line, _, [d(Line, error, Msg)]) :- !,
    %   A clause for another module would outlive the rule module that is dropped on reload,
    %   with its body still running in that (freed) module: found by fuzz_rules as a crash in
    %   libswipl a few loads later (docs/reliability.md). It would also let a rule file add
    %   hooks to other modules.
    (   callable(Head) -> functor(Head, Name, Arity) ; Name = Head, Arity = 0 ),
    format(string(Msg), "a rule file defines its own predicates only: found a clause for ~q:~q/~d",
           [Module, Name, Arity]).
helper_head_diags(Head, Line, _, [d(Line, error, Msg)]) :-
    \+ callable(Head), !,
    format(string(Msg), "expected a clause head, found ~q", [Head]).
helper_head_diags(Head, Line, _, [d(Line, error, Msg)]) :-
    functor(Head, Name, Arity),
    relation(Name/Arity), !,
    format(string(Msg), "~q/~d is a function of ctxsar and cannot be redefined", [Name, Arity]).
helper_head_diags(Head, Line, _, [d(Line, error, Msg)]) :-
    predicate_property(system:Head, defined), !,
    functor(Head, Name, Arity),
    format(string(Msg), "~q/~d is a built-in or library predicate and cannot be redefined", [Name, Arity]).
helper_head_diags(Head, Line, _, [d(Line, error, Msg)]) :-
    functor(Head, Name, _),
    sub_atom(Name, 0, _, _, '$'), !,
    format(string(Msg), "~q: names starting with $ are reserved", [Name]).
helper_head_diags(_, _, _, []).

directive(Dir, Line, _, D, [d(Line, error, Msg)|D]) :-
    var(Dir), !,
    Msg = "a directive must not be a variable".
directive(function(Spec), Line, M, D0, D) :- !,
    (   Spec = Name/Arity, atom(Name), integer(Arity), Arity >= 1
    ->  assertz(M:'$ctxsar_function'(Name, Arity)), D = D0
    ;   format(string(Msg), "expected ':- function(Name/Arity)' with Arity >= 1, found ~q", [Spec]),
        D = [d(Line, error, Msg)|D0]
    ).
directive(Dir, _, _, D, D) :-
    allowed_directive(Dir), !.
directive(Dir, Line, _, D, [d(Line, error, Msg)|D]) :-
    format(string(Msg), "directive not allowed in a rule file: ~W (allowed: function/1, discontiguous/1, use_module(library(L)) for L in lists, apply, aggregate, pairs)", [Dir, [quoted(true), ignore_ops(true)]]).

%   rule_diags(+Line, +Cond, +Assigns, +VarNames, +Singletons, -Diags)
%   The checks of one rule that need no other rule: the assignments and singleton variables.
rule_diags(Line, Cond, Assigns, Vs, Ss, Diags) :-
    assignments(Assigns, As, ShapeDiags0),
    frontier_scope_diags(Line, Cond, As, ScopeDiags),
    maplist(diag_at(Line), ShapeDiags0, ShapeDiags),
    foldl(check_assignment(Line, Vs), As, [], AssignDiagsR),
    reverse(AssignDiagsR, AssignDiags),
    duplicate_diags(As, Line, DupDiags),
    singleton_diags(Ss, Line, SD),
    append([ShapeDiags, AssignDiags, DupDiags, SD, ScopeDiags], Diags).

%   frontier(F) is bound only while a per-frontier parameter is asked: in a rule that decides a
%   per-cycle parameter it never holds.
frontier_scope_diags(Line, Cond, As, Diags) :-
    findall(d(Line, warning, Msg),
            ( body_goal(Cond, frontier(_)),
              member(P = _, As), atom(P),
              parameter(P, _, _, _, cycle),
              format(string(Msg), "frontier(F) is bound only for per-frontier parameters (invalidate_frontier): this rule never decides ~w", [P]) ),
            Diags0),
    sort(Diags0, Diags).

diag_at(Line, Msg, d(Line, error, Msg)).

%   assignments(+Term, -Pairs, -Errors): [P = V, ...], (P = V, Q = W) or P = V.
assignments(T, [], ["expected assignments 'Parameter = value' after 'then', found a variable"]) :-
    var(T), !.
assignments([], [], []) :- !.
assignments([H|T], As, Es) :- !,
    assignments(H, A1, E1),
    assignments(T, A2, E2),
    append(A1, A2, As),
    append(E1, E2, Es).
assignments((A, B), As, Es) :- !,
    assignments([A, B], As, Es).
assignments(P = V, [P = V], []) :- !.
assignments(T, [], [Msg]) :-
    format(string(Msg), "expected an assignment 'Parameter = value' after 'then', found ~q", [T]).

check_assignment(Line, Vs, P = _, D, [d(Line, error, Msg)|D]) :-
    var(P), !,
    (   member(Name = Var, Vs), Var == P
    ->  downcase_atom(Name, Lower),
        format(string(Msg), "~w is a variable: parameter names are lower-case atoms (~w)", [Name, Lower])
    ;   Msg = "the parameter is a variable: parameter names are lower-case atoms"
    ).
check_assignment(Line, _, P = _, D, [d(Line, error, Msg)|D]) :-
    \+ atom(P), !,
    format(string(Msg), "expected a parameter name, found ~q", [P]).
check_assignment(Line, _, P = _, D, [d(Line, error, Msg)|D]) :-
    \+ parameter(P, _, _, _, _), !,
    unknown_parameter_message(P, Msg).
check_assignment(Line, Vs, P = V, D, [d(Line, error, Msg)|D]) :-
    var(V), !,
    (   member(Name = Var, Vs), Var == V
    ->  format(string(Msg), "~w = ~w: the value is a variable; values are atoms of the domain of ~w", [P, Name, P])
    ;   format(string(Msg), "~w: the value is a variable", [P])
    ).
check_assignment(Line, _, P = V, D, [d(Line, error, Msg)|D]) :-
    parameter(P, _, Domain, _, _),
    \+ memberchk(V, Domain), !,
    atomic_list_concat(Domain, ', ', DomainText),
    (   value_alias(P, V, Canonical)
    ->  format(string(Msg), "~q is not a value of ~w (did you mean ~w?); expected one of ~w", [V, P, Canonical, DomainText])
    ;   format(string(Msg), "~q is not a value of ~w; expected one of ~w", [V, P, DomainText])
    ).
check_assignment(_, _, _, D, D).

unknown_parameter_message(P, Msg) :-
    (   downcase_atom(P, Lower), Lower \== P, parameter(Lower, _, _, _, _)
    ->  format(string(Msg), "unknown parameter ~q (parameter names are lower case: ~w)", [P, Lower])
    ;   downcase_atom(P, Lower), parameter_alias(Lower, Canonical)
    ->  format(string(Msg), "unknown parameter ~q (the paper's name for ~w)", [P, Canonical])
    ;   findall(N, parameter(N, _, _, _, _), Ns),
        atomic_list_concat(Ns, ', ', NsText),
        format(string(Msg), "unknown parameter ~q; expected one of ~w", [P, NsText])
    ).

duplicate_diags(As, Line, Diags) :-
    findall(d(Line, error, Msg),
            ( nth1(I, As, P = _), atom(P),
              nth1(J, As, P = _), J > I,
              format(string(Msg), "~w is assigned twice in the same rule", [P]) ),
            Diags0),
    sort(Diags0, Diags).

singleton_diags(Ss, Line, Diags) :-
    findall(d(Line, warning, Msg),
            ( member(Name = _, Ss),
              \+ sub_atom(Name, 0, _, _, '_'),
              format(string(Msg), "singleton variable ~w (name it _~w if that is meant)", [Name, Name]) ),
            Diags).

collect_rule_diags(Rules, Diags) :-
    findall(D, ( member(rule(_, _, _, _, Ds), Rules), member(D, Ds) ), Diags).

%   check_rule(+Rule, +Shadow0, -Shadow): the shadowing check, in file order. Shadow holds,
%   per parameter, the earlier rules' conditions, and the diagnostics found so far. A rule is
%   reported when an earlier rule that decides the same parameter has a condition that is always
%   true, or the same condition.
check_rule(rule(Line, Cond, Assigns, _, _), shadow(Seen0, D0), shadow(Seen, D)) :-
    assignments(Assigns, As, _),
    foldl(shadow_one(Line, Cond), As, Seen0-D0, Seen-D).

shadow_one(Line, Cond, P = _, Seen0-D0, Seen-D) :-
    atom(P), !,
    (   member(seen(P, L0, C0), Seen0),
        L0 \== Line,                       % twice in one rule: reported as a duplicate
        ( always_true(C0) -> Why = always ; C0 =@= Cond -> Why = same )
    ->  (   Why == always
        ->  format(string(Msg), "this rule never decides ~w: the rule at line ~d decides it first and its condition is always true", [P, L0])
        ;   format(string(Msg), "this rule never decides ~w: the rule at line ~d has the same condition and decides it first", [P, L0])
        ),
        D = [d(Line, error, Msg)|D0]
    ;   D = D0
    ),
    append(Seen0, [seen(P, Line, Cond)], Seen).
shadow_one(_, _, _, S, S).

%   Never binds: a variable condition (`if X then ...`, found by fuzz_rules) is not "always
%   true", and unifying it with (A, B) recursed without end.
always_true(C) :- C == true.
always_true(C) :- nonvar(C), C = (A, B), always_true(A), always_true(B).

assert_helper(_, helper(_, _:_, _)) :- !.      % refused (helper_head_diags/4), never asserted
assert_helper(M, helper(_Line, Head, Body)) :-
    expand_body(Body, M, Body1),
    catch(assertz(M:(Head :- Body1)), _, true).

assert_rule(M, rule(Line, Cond, Assigns, Vs, Diags)) :-
    (   ground_errors(Diags)
    ->  true                                   % a rule with errors is not compiled
    ;   expand_body(Cond, M, Body),
        hoist(Body, H, Fast),
        assignments(Assigns, As, _),
        forall(member(P = V, As),
               (   assertz(M:('$ctxsar_rule'(P, V, Line, Vs, H) :- Fast)),
                   decision_code(P, V, Line, Code),
                   assertz(M:('$ctxsar_code'(P, Code, H) :- Fast))
               )),
        assertz(M:'$ctxsar_rule_source'(Line, Body))
    ).

%   decision_code(+Param, +Value, +Line, -Code): a decision as one integer, Line * 16 + the
%   value's index in the parameter's domain (domains have at most 16 values), so that the C++
%   side reads a whole cycle as a flat term of integers.
decision_code(P, V, Line, Code) :-
    parameter(P, _, Domain, _, _),
    nth0(I, Domain, V), !,
    Code is Line * 16 + I.

%   hoist(+Body, ?H, -Fast): the functions that every cycle asks with the same arguments are
%   computed once per cycle, before any rule runs, and handed to each rule in
%   H = h(Mobility, Victims, Now, Frontier, FrontierPos): mobility(robotPos, X) becomes X = Mobility,
%   victims(robotPos, X) becomes X = Victims, now(X) becomes X = Now. They are pure reads of the
%   snapshot, so the result is the same; Table 3's nine rules then make no foreign call at all.
%   frontier(X) reads the frontier being asked from H too (none in the per-cycle part), and
%   frontierPos(X, P) of that frontier reads its position, computed once per frontier.
hoist(G, _, G) :- var(G), !.
hoist((A, B), H, (A1, B1)) :- !, hoist(A, H, A1), hoist(B, H, B1).
hoist((A ; B), H, (A1 ; B1)) :- !, hoist(A, H, A1), hoist(B, H, B1).
hoist((A -> B), H, (A1 -> B1)) :- !, hoist(A, H, A1), hoist(B, H, B1).
hoist((A *-> B), H, (A1 *-> B1)) :- !, hoist(A, H, A1), hoist(B, H, B1).
hoist(\+ A, H, \+ A1) :- !, hoist(A, H, A1).
hoist(findall(T, A, L), H, findall(T, A1, L)) :- !, hoist(A, H, A1).
hoist(forall(A, B), H, forall(A1, B1)) :- !, hoist(A, H, A1), hoist(B, H, B1).
hoist(aggregate_all(S, A, R), H, aggregate_all(S, A1, R)) :- !, hoist(A, H, A1).
hoist(once(A), H, once(A1)) :- !, hoist(A, H, A1).
hoist(ignore(A), H, ignore(A1)) :- !, hoist(A, H, A1).
hoist(mobility(P, X), h(Mob, _, _, _, _), X = Mob) :- P == robotPos, !.
hoist(victims(P, X), h(_, Vic, _, _, _), X = Vic) :- P == robotPos, !.
hoist(now(X), h(_, _, Now, _, _), X = Now) :- !.
hoist(frontier(X), h(_, _, _, F, _), (integer(F), X = F)) :- !.
hoist(frontierPos(X, P), h(_, _, _, F, FPos), ( X == F -> FPos \== none, P = FPos ; frontierPos(X, P) )) :- !.
hoist(G, _, G).

%   The goal that computes H at the start of a cycle (no frontier there).
hoisted_goal(h(Mob, Vic, Now, none, none), (mobility(robotPos, Mob), victims(robotPos, Vic), now(Now))).

%   The loop over frontiers, as generated into the rule module: Name(Ids, H, Out) calls
%   Body(h(..., Id, Pos), Decided) per frontier; Wrap(Id, Decided, Item) is the item of Out.
%   b_setval(ctxsar_frontier, Id) only when a helper predicate calls frontier/1 (a rule's own
%   frontier(F) reads H).
frontier_loop(M, Name, Body, Global, Wrap) :-
    Empty =.. [Name, [], _, []],
    assertz(M:Empty),
    Head =.. [Name, [Id|Rest], h(Mob, Vic, Now, F0, P0), [Item|More]],
    Step =.. [Body, h(Mob, Vic, Now, Id, Pos), Decided],
    Next =.. [Name, Rest, h(Mob, Vic, Now, F0, P0), More],
    call(Wrap, Id, Decided, Item),
    (   Global == true
    ->  Goal = (b_setval(ctxsar_frontier, Id), Locate, Step, Next)
    ;   Goal = (Locate, Step, Next)
    ),
    Locate = ( frontierPos(Id, Pos0) -> Pos = Pos0 ; Pos = none ),   % an id not in the snapshot
    assertz(M:(Head :- Goal)).

frontier_item(Id, D, f(Id, D)).
frontier_codes_item(_, D, D).

ground_errors(Diags) :-
    memberchk(d(_, error, _), Diags).

		 /*******************************
		 *     FUNCTION NOTATION        *
		 *******************************/

%!  expand_body(+Goal, +Module, -Expanded) is det.
%   Compiles the function notation away: a comparison whose side is a function term, such as
%   mobility(robotPos) == hardMobility, becomes mobility(robotPos, V), V == hardMobility; a
%   function term in an argument of any goal, such as critical(frontierPos(F)), becomes
%   frontierPos(F, P), critical(P). != is \==; and/or/not are ','/;/\+. Arithmetic
%   comparisons on a function value that is not a number (unknown) fail instead of raising.
expand_body(G, _, call(G)) :- var(G), !.
expand_body((A, B), M, (EA, EB)) :- !, expand_body(A, M, EA), expand_body(B, M, EB).
expand_body((A and B), M, (EA, EB)) :- !, expand_body(A, M, EA), expand_body(B, M, EB).
expand_body((A ; B), M, (EA ; EB)) :- !, expand_body(A, M, EA), expand_body(B, M, EB).
expand_body((A or B), M, (EA ; EB)) :- !, expand_body(A, M, EA), expand_body(B, M, EB).
expand_body((A -> B), M, (EA -> EB)) :- !, expand_body(A, M, EA), expand_body(B, M, EB).
expand_body((A *-> B), M, (EA *-> EB)) :- !, expand_body(A, M, EA), expand_body(B, M, EB).
expand_body(\+ A, M, \+ EA) :- !, expand_body(A, M, EA).
expand_body(not(A), M, \+ EA) :- !, expand_body(A, M, EA).
expand_body(findall(T, G, L), M, findall(T, EG, L)) :- !, expand_body(G, M, EG).
expand_body(forall(C, A), M, forall(EC, EA)) :- !, expand_body(C, M, EC), expand_body(A, M, EA).
expand_body(aggregate_all(S, G, R), M, aggregate_all(S, EG, R)) :- !, expand_body(G, M, EG).
expand_body(once(G), M, once(EG)) :- !, expand_body(G, M, EG).
expand_body(ignore(G), M, ignore(EG)) :- !, expand_body(G, M, EG).
expand_body(Cmp, M, Expanded) :-
    comparison(Cmp, Op, L, R), !,
    expand_value(L, M, GL, VL),
    expand_value(R, M, GR, VR),
    (   GL == true, GR == true
    ->  Core =.. [Op, VL, VR], Expanded = Core
    ;   compare_goal(Op, VL, VR, Core),
        conj([GL, GR, Core], Expanded)
    ).
expand_body(G, M, Expanded) :-
    compound(G), !,
    G =.. [F|Args],
    foldl(expand_arg(M), Args, Args1, [], GoalsR),
    G1 =.. [F|Args1],
    reverse(GoalsR, Goals),
    append(Goals, [G1], All),
    conj(All, Expanded).
expand_body(G, _, G).

comparison(A == B,  ==,  A, B).
comparison(A \== B, \==, A, B).
comparison(A < B,   <,   A, B).
comparison(A > B,   >,   A, B).
comparison(A =< B,  =<,  A, B).
comparison(A >= B,  >=,  A, B).
comparison(A =:= B, =:=, A, B).
comparison(A =\= B, =\=, A, B).

compare_goal(Op, L, R, G) :-
    memberchk(Op, [<, >, =<, >=, =:=, =\=]), !,
    C =.. [Op, L, R],
    G = (ctxsar_rules:numeric_value(L), ctxsar_rules:numeric_value(R), C).
compare_goal(Op, L, R, G) :-
    G =.. [Op, L, R].

%   numeric_value(+X): X is a number, or an arithmetic expression over numbers (T - 5).
:- public numeric_value/1.
numeric_value(X) :- number(X), !.
numeric_value(X) :- compound(X), X =.. [_|Args], Args \== [], maplist(numeric_value, Args).

expand_value(T, M, Goal, V) :-
    compound(T),
    functor(T, Name, Arity),
    is_function(M, Name, Arity), !,
    T =.. [Name|Args],
    foldl(expand_arg(M), Args, Args1, [], GoalsR),
    append(Args1, [V], CallArgs),
    Call =.. [Name|CallArgs],
    reverse(GoalsR, Goals),
    append(Goals, [Call], All),
    conj(All, Goal).
expand_value(T, _, true, T).

expand_arg(M, A, V, G0, [G|G0]) :-
    compound(A),
    functor(A, Name, Arity),
    is_function(M, Name, Arity), !,
    expand_value(A, M, G, V).
expand_arg(_, A, A, G, G).

is_function(_, Name, Arity) :- function(Name, Arity), !.
is_function(M, Name, Arity) :- catch(M:'$ctxsar_function'(Name, Arity), _, fail), !.

conj(Goals, G) :-
    exclude(==(true), Goals, Gs),
    (   Gs == [] -> G = true
    ;   conj_(Gs, G)
    ).
conj_([G], G) :- !.
conj_([G|Gs], (G, R)) :- conj_(Gs, R).

		 /*******************************
		 *   UNDEFINED CALLS, SAFETY    *
		 *******************************/

helper_diags(M, Helpers, Diags) :-
    findall(D,
            ( member(helper(Line, _, Body), Helpers),
              expand_body(Body, M, B1),
              undefined_diag(M, B1, Line, D) ),
            Diags0),
    findall(D,
            ( clause(M:'$ctxsar_rule_source'(Line, Body), true),
              undefined_diag(M, Body, Line, D) ),
            Diags1),
    append(Diags0, Diags1, Diags2),
    sort(Diags2, Diags).

undefined_diag(M, Body, Line, d(Line, error, Msg)) :-
    body_goal(Body, G),
    callable(G),
    \+ defined_goal(M, G),
    functor(G, Name, Arity),
    (   function(Name, Arity)
    ->  format(string(Msg), "~q/~d is a function: compare its value (e.g. ~q(...) == Value)", [Name, Arity, Name])
    ;   format(string(Msg), "call of undefined predicate ~q/~d", [Name, Arity])
    ).

body_goal(G, _) :- var(G), !, fail.
body_goal((A, B), G) :- !, ( body_goal(A, G) ; body_goal(B, G) ).
body_goal((A ; B), G) :- !, ( body_goal(A, G) ; body_goal(B, G) ).
body_goal((A -> B), G) :- !, ( body_goal(A, G) ; body_goal(B, G) ).
body_goal((A *-> B), G) :- !, ( body_goal(A, G) ; body_goal(B, G) ).
body_goal(\+ A, G) :- !, body_goal(A, G).
body_goal(findall(_, A, _), G) :- !, body_goal(A, G).
body_goal(forall(A, B), G) :- !, ( body_goal(A, G) ; body_goal(B, G) ).
body_goal(aggregate_all(_, A, _), G) :- !, body_goal(A, G).
body_goal(once(A), G) :- !, body_goal(A, G).
body_goal(ignore(A), G) :- !, body_goal(A, G).
body_goal(call(A), G) :- !, nonvar(A), body_goal(A, G).
body_goal(_:_, _) :- !, fail.       % module-qualified goals are checked by the sandbox
body_goal(G, G).

defined_goal(_, G) :- \+ callable(G), !.
defined_goal(M, G) :- functor(G, Name, Arity), current_predicate(M:Name/Arity), !.
defined_goal(_, G) :- functor(G, Name, Arity), relation(Name/Arity), !.
defined_goal(_, G) :- predicate_property(system:G, defined), !.
defined_goal(M, G) :- functor(G, Name, Arity), '$find_library'(M, Name, Arity, _, _), !.

%   safety_diags: rules run restricted. A rule or helper whose body could halt the process, run
%   a shell command, write files or open sockets is refused at load time (library(sandbox)).
safety_diags(M, Rules, Helpers, Diags) :-
    findall(D,
            ( member(rule(Line, _, _, _, _), Rules),
              clause(M:'$ctxsar_rule_source'(Line, Body), true),
              unsafe_diag(M, Body, Line, D) ),
            D1),
    findall(D,
            ( member(helper(Line, Head, _), Helpers),
              unsafe_diag(M, Head, Line, D) ),
            D2),
    append(D1, D2, D3),
    sort(D3, Diags).

unsafe_diag(M, Goal, Line, d(Line, error, Msg)) :-
    blocking_call(M, Goal, Name/Arity), !,
    format(string(Msg), "~q/~d blocks the context loop: rules may not sleep or wait", [Name, Arity]).
unsafe_diag(M, Goal, Line, d(Line, error, Msg)) :-
    stateful_call(M, Goal, Name/Arity), !,
    format(string(Msg), "~q/~d changes state between cycles: a cycle must depend on its snapshot only", [Name, Arity]).
unsafe_diag(M, Goal, Line, d(Line, error, Msg)) :-
    catch(( safe_goal(M:Goal) -> fail ; Msg = "the rule cannot be proven safe" ),
          E,
          unsafe_message(E, Msg)).

%   Calls that sandbox allows but that block without inferences, so that neither the inference
%   limit nor the wall-clock backstop (which acts between inferences) could stop them.
blocking(sleep/1).
blocking(thread_get_message/1).
blocking(thread_get_message/2).
blocking(thread_get_message/3).
blocking(thread_join/1).
blocking(thread_join/2).

%   Calls that sandbox allows but that would let one cycle change what the next decides, so
%   that replaying a recorded mission would not give the recorded decisions.
stateful(assert/1).
stateful(asserta/1).
stateful(assertz/1).
stateful(retract/1).
stateful(retractall/1).
stateful(nb_setval/2).
stateful(b_setval/2).
stateful(flag/3).
stateful(recorda/3).
stateful(recordz/3).
stateful(erase/1).

stateful_call(M, Goal, PI) :-
    reachable_goal(M, Goal, [], G),
    functor(G, Name, Arity),
    PI = Name/Arity,
    stateful(PI), !.

blocking_call(M, Goal, PI) :-
    reachable_goal(M, Goal, [], G),
    functor(G, Name, Arity),
    PI = Name/Arity,
    blocking(PI), !.

%   reachable_goal(+M, +Goal, +Seen, -G): G is a goal called by Goal, directly or through the
%   rule file's helper predicates.
reachable_goal(M, Goal, Seen, G) :-
    body_goal(Goal, G0),
    callable(G0),
    (   G = G0
    ;   functor(G0, N, A), \+ memberchk(N/A, Seen),
        current_predicate(M:N/A), functor(H, N, A),
        \+ predicate_property(M:H, imported_from(_)),
        clause(M:H, B),
        reachable_goal(M, B, [N/A|Seen], G)
    ).

unsafe_message(error(permission_error(call, sandboxed, G), _), Msg) :- !,
    strip_module(G, _, Plain),
    functor(Plain, Name, Arity),
    format(string(Msg), "unsafe call of ~q/~d: rules may not halt the process, run commands, write files or open sockets", [Name, Arity]).
unsafe_message(error(existence_error(_, _), _), _) :- !,
    fail.                               % an undefined call: reported already
unsafe_message(error(instantiation_error, sandbox(G, _)), Msg) :- !,
    format(string(Msg), "cannot prove a call safe: the goal is not known at load time (~q)", [G]).
unsafe_message(E, Msg) :-
    message_string(E, M0),
    format(string(Msg), "cannot prove the rule safe: ~w", [M0]).

		 /*******************************
		 *          EVALUATION          *
		 *******************************/

%   The parameters decided once per cycle, and those asked per frontier, in schema order.
:- dynamic cycle_params/1, frontier_params/1.
init_params :-
    findall(P, parameter(P, _, _, _, cycle), Ps),
    findall(P, parameter(P, _, _, _, frontier), Fs),
    retractall(cycle_params(_)), retractall(frontier_params(_)),
    assertz(cycle_params(Ps)), assertz(frontier_params(Fs)).
:- initialization(init_params).

%!  cycle(+Module, +Why, -Decisions) is det.
%   Decides every per-cycle parameter. Decisions is a list, in schema order, of
%   d(Param, Value, Line, Bindings): Line is the deciding rule's line or 0 for the default;
%   Bindings is "" unless Why is true, then the condition's variable bindings as a string.
cycle(M, Why, Ds) :-
    M:'$ctxsar_cycle'(Ds0),
    maplist(with_bindings(Why), Ds0, Ds).

with_bindings(false, d(P, V, L, _), d(P, V, L, "")) :- !.
with_bindings(true, d(P, V, L, B0), d(P, V, L, B)) :-
    (   L =:= 0 -> B = "" ; bindings(B0, B) ).

bindings(Vs, S) :-
    format(string(S), "~W", [Vs, [quoted(true), portray(true), max_depth(10)]]).

%!  frontier_cycle(+Module, +Why, +FrontierIds, -Decisions) is det.
%   Asks every per-frontier parameter for each frontier, with frontier(F) bound.
%   Decisions is a list of f(Id, [d(Param, Value, Line, Bindings), ...]).
frontier_cycle(M, Why, Ids, Ds) :-
    M:'$ctxsar_frontiers'(Ids, Ds0),
    maplist(frontier_bindings(Why), Ds0, Ds),
    b_setval(ctxsar_frontier, none).

frontier_bindings(Why, f(F, D0), f(F, D)) :-
    maplist(with_bindings(Why), D0, D).

%   generate_cycle(+M): compiles, into the rule module, the cycle for its rules:
%
%     '$ctxsar_cycle'([d(motion_planner, V1, L1, B1), ...]) :-
%         (   '$ctxsar_rule'(motion_planner, V1, L1, B1) -> true
%         ;   V1 = coarsePlanner, L1 = 0, B1 = []          % the schema's default
%         ),
%         ...
%
%   one call per parameter, module-local, indexed on the parameter: no meta-call, no schema
%   lookup at run time; the hoisted functions (hoist/3) are computed once, first.
%   '$ctxsar_frontiers'/2 does the same for the per-frontier parameters of each frontier.
generate_cycle(M, Helpers) :-
    (   member(helper(_, _, B), Helpers), body_goal(B, frontier(_))
    ->  Global = true
    ;   Global = false
    ),
    cycle_params(Ps),
    hoisted_goal(H, Hoisted),
    decide_body(Ps, H, Ds, Decide),
    assertz(M:('$ctxsar_cycle'(Ds) :- Hoisted, Decide)),
    frontier_params(Fs),
    decide_body(Fs, HF, FDs, FDecide),
    hoisted_goal(H2, Hoisted2),
    assertz(M:('$ctxsar_frontier_cycle'(HF, FDs) :- FDecide)),
    assertz(M:('$ctxsar_frontiers'(Ids, Out) :- Hoisted2, '$ctxsar_frontier_loop'(Ids, H2, Out))),
    frontier_loop(M, '$ctxsar_frontier_loop', '$ctxsar_frontier_cycle', true, frontier_item),
    %   The same as codes: '$ctxsar_codes'(r(C1, ..., Cn)) and, per frontier, r(C1, ..., Ck).
    hoisted_goal(HC, HoistedC),
    codes_body(Ps, HC, Cs, CodesBody),
    CodesTerm =.. [r|Cs],
    assertz(M:('$ctxsar_codes'(CodesTerm) :- HoistedC, CodesBody)),
    codes_body(Fs, HFC, FCs, FCodesBody),
    (   FCs = [Single] -> FCodesTerm = Single      % one per-frontier parameter: a bare integer
    ;   FCodesTerm =.. [r|FCs]
    ),
    assertz(M:('$ctxsar_frontier_codes'(HFC, FCodesTerm) :- FCodesBody)),
    hoisted_goal(HC2, HoistedC2),
    assertz(M:('$ctxsar_frontiers_codes'(Ids2, Out2) :- HoistedC2, '$ctxsar_frontier_codes_loop'(Ids2, HC2, Out2))),
    frontier_loop(M, '$ctxsar_frontier_codes_loop', '$ctxsar_frontier_codes', Global, frontier_codes_item),
    compile_predicates([ M:'$ctxsar_cycle'/1, M:'$ctxsar_frontier_cycle'/2,
                         M:'$ctxsar_frontiers'/2, M:'$ctxsar_frontier_loop'/3,
                         M:'$ctxsar_codes'/1, M:'$ctxsar_frontier_codes'/2,
                         M:'$ctxsar_frontiers_codes'/2, M:'$ctxsar_frontier_codes_loop'/3 ]).

codes_body(Ps, H, Cs, Body) :-
    maplist(code_goal(H), Ps, Cs, Goals),
    conj(Goals, Body).

code_goal(H, P, C, ( '$ctxsar_code'(P, C0, H) -> C = C0 ; C = Default )) :-
    parameter(P, _, Domain, DefaultValue, _),
    nth0(Default, Domain, DefaultValue), !.

decide_body(Ps, H, Ds, Body) :-
    maplist(decide_goal(H), Ps, Ds, Goals),
    conj(Goals, Body).

decide_goal(H, P, d(P, V, L, B), ( '$ctxsar_rule'(P, V, L, B, H) -> true ; V = Default, L = 0, B = [] )) :-
    parameter(P, _, _, Default, _).

%!  bounded_call(:Goal, +InferenceLimit, +Token) is semidet.
%   Runs Goal once within InferenceLimit inferences. Throws ctxsar_limit(inferences, Limit) when
%   the limit is hit. Token identifies the cycle for the wall-clock watchdog (abort_cycle/1).
bounded_call(Goal, Limit, Token) :-
    nb_setval(ctxsar_cycle, Token),
    call_with_inference_limit(Goal, Limit, R),
    nb_setval(ctxsar_cycle, none),
    (   R == inference_limit_exceeded
    ->  throw(ctxsar_limit(inferences, Limit))
    ;   true
    ).

%   abort_cycle(+Token): signalled into a querying thread by the C++ watchdog when a cycle runs
%   past its wall-clock backstop. It throws only if that same cycle is still running.
:- public abort_cycle/2.
abort_cycle(Token, Seconds) :-
    (   nb_current(ctxsar_cycle, Token)
    ->  throw(ctxsar_limit(time, Seconds))
    ;   true
    ).

%!  code_cycle(+Module, +FrontierIds, -Codes, -FrontierCodes) is det.
%   The C++ bridge's cycle: Codes is r(C1, ..., Cn), one decision_code/4 per per-cycle
%   parameter in schema order; FrontierCodes a list with one r(...) per frontier, or one
%   integer per frontier when there is a single per-frontier parameter.
code_cycle(M, [], Codes, []) :- !,
    M:'$ctxsar_codes'(Codes).
code_cycle(M, Ids, Codes, Fs) :-
    M:'$ctxsar_codes'(Codes),
    M:'$ctxsar_frontiers_codes'(Ids, Fs),
    b_setval(ctxsar_frontier, none).

%!  code_frontier_cycle(+Module, +FrontierIds, -FrontierCodes) is det.
code_frontier_cycle(M, Ids, Fs) :-
    M:'$ctxsar_frontiers_codes'(Ids, Fs),
    b_setval(ctxsar_frontier, none).

%!  fast_cycle(+Module, +FrontierIds, -Decisions, -FrontierDecisions) is det.
%   The C++ bridge's cycle when bindings are asked for (--why): as cycle/3 and frontier_cycle/4, with the raw
%   binding lists (Name=Value pairs) left in Decisions for the caller to print.
fast_cycle(M, [], Ds, []) :- !,
    M:'$ctxsar_cycle'(Ds).
fast_cycle(M, Ids, Ds, Fs) :-
    M:'$ctxsar_cycle'(Ds),
    M:'$ctxsar_frontiers'(Ids, Fs),
    b_setval(ctxsar_frontier, none).

%!  fast_frontier_cycle(+Module, +FrontierIds, -FrontierDecisions) is det.
fast_frontier_cycle(M, Ids, Fs) :-
    M:'$ctxsar_frontiers'(Ids, Fs),
    b_setval(ctxsar_frontier, none).

%!  explain_cycle_error(+Module, +Error, +Limit, +FrontierIds, -Kind, -Line) is det.
%   Classifies the exception of a failed cycle (Kind: rule_exception, inferences, time) and
%   finds the rule it came from (Line, 0 when it cannot be located) by trying each rule alone,
%   in evaluation order, within the same inference limit. This runs only on the error path, so
%   the normal cycle pays nothing for it; the snapshot is immutable, so the retry sees the
%   same state.
explain_cycle_error(M, E, Limit, Ids, Kind, Line) :-
    explain_cycle_error(M, E, Limit, Ids, explain, Kind, Line).

%   With Token, the watchdog can stop a rule that is slow without inferences while it is
%   being retried; that rule is then the one located.
explain_cycle_error(M, E, Limit, Ids, Token, Kind, Line) :-
    nb_setval(ctxsar_cycle, Token),
    error_kind(E, Kind),
    (   locate_rule_error(M, Limit, Ids, Line0) -> Line = Line0 ; Line = 0 ),
    nb_setval(ctxsar_cycle, none).

error_kind(ctxsar_limit(inferences, _), inferences) :- !.
error_kind(ctxsar_limit(time, _), time) :- !.
error_kind(_, rule_exception).

locate_rule_error(M, Limit, _, Line) :-
    b_setval(ctxsar_frontier, none),
    cycle_params(Ps),
    member(P, Ps),
    raising_rule(M, P, Limit, Line),
    !.
locate_rule_error(M, Limit, Ids, Line) :-
    frontier_params(Ps),
    member(F, Ids),
    b_setval(ctxsar_frontier, F),
    member(P, Ps),
    raising_rule(M, P, Limit, Line),
    !.

raising_rule(M, P, Limit, Line) :-
    hoisted_goal(h(Mob, Vic, Now, _, _), Hoisted),
    catch(M:Hoisted, _, fail),
    (   nb_current(ctxsar_frontier, F), integer(F), catch(M:frontierPos(F, FPos), _, fail)
    ->  true
    ;   F = none, FPos = none
    ),
    H = h(Mob, Vic, Now, F, FPos),
    clause(M:'$ctxsar_rule'(P, _, Line, _, H), Body),
    catch(call_with_inference_limit(M:Body, Limit, R), _, R = error),
    memberchk(R, [error, inference_limit_exceeded]).

%!  exception_message(+Error, -Message) is det.
%   Prolog's own message for an exception, as one string.
exception_message(ctxsar_limit(inferences, L), Msg) :- !,
    format(string(Msg), "the cycle exceeded its bound of ~d inferences (a rule that loops or recurses without end?)", [L]).
exception_message(ctxsar_limit(time, S), Msg) :- !,
    format(string(Msg), "the cycle ran past its wall-clock backstop of ~w s", [S]).
exception_message(ctxsar_error(Text), Msg) :- !,
    format(string(Msg), "~w", [Text]).
exception_message(E, Msg) :-
    message_string(E, Msg).

		 /*******************************
		 *      INTERACTIVE QUERIES     *
		 *******************************/

%   Queries typed by a user or a test run in module ctxsar_ask, which sees the functions.
:- initialization(( set_module(ctxsar_ask:base(system)),
                    add_import_module(ctxsar_ask, ctxsar_fn, end) )).

%!  ask(+GoalText, +Max, +Limit, -Solutions) is det.
%   Runs a goal written in the rule language (function notation included) on the calling
%   thread's snapshot, bounded by Limit inferences; Solutions holds up to Max strings
%   "X = value, Y = value" ("true" for a solution without variables).
ask(Text, Max, Limit, Solutions) :-
    string_codes(Text, Codes0),
    bang_equal(Codes0, Codes),
    string_codes(Text1, Codes),
    term_string(G, Text1, [variable_names(Vs), module(ctxsar_syntax)]),
    expand_body(G, ctxsar_ask, G1),
    findnsols(Max, S,
              ( call_with_inference_limit(ctxsar_ask:G1, Limit, R),
                (   R == inference_limit_exceeded
                ->  throw(ctxsar_limit(inferences, Limit))
                ;   true
                ),
                solution_text(Vs, S) ),
              Solutions0),
    !,
    Solutions = Solutions0.

solution_text([], "true") :- !.
solution_text(Vs, S) :-
    findall(T, ( member(N = V, Vs), \+ sub_atom(N, 0, _, _, '_'), nonvar(V),
                 format(string(T), "~w = ~W", [N, V, [quoted(true)]]) ), Ts),
    (   Ts == [] -> S = "true" ; atomic_list_concat(Ts, ', ', A), atom_string(A, S) ).
