/*  Tests of the rule language itself (DESIGN §2; prolog/lib/ctxsar_rules.pl), on the small
    rule files in prolog/tests/rules/.

    Run: ctxsar rules test prolog/tests/rule_language.plt   (ctest: plunit_rule_language)

    Rule lines are not written here: each rule file marks the line where a rule (or an error)
    starts with a comment "% @name" at its end, and marker_line/3 finds it, so the tests assert
    exact line numbers and still survive an edit of a file's header.

    Snapshots on maps/example/apriori.yaml: mobility by x [0,10) easy, [10,20) medium,
    [20,30) hard, >= 30 unknown; victims by y [0,7) easy, [7,14) medium, [14,20) hard.
*/
:- use_module(library(plunit)).
:- use_module(library(lists)).

:- dynamic plt_dir/1.
:- prolog_load_context(directory, Dir), retractall(plt_dir(_)), assertz(plt_dir(Dir)).

%   marker_line(+RuleFile, +Marker, -Line): the line of RuleFile (relative to this folder)
%   that ends with "% @Marker".
marker_line(File, Marker, Line) :-
    plt_dir(Dir),
    directory_file_path(Dir, File, Path),
    read_file_to_string(Path, Text, []),
    split_string(Text, "\n", "", Lines),
    atom_concat('% @', Marker, Tag),
    nth1(Line, Lines, L),
    split_string(L, "", " \t\r", [Trimmed]),
    string_concat(_, Tag, Trimmed),
    !.
marker_line(File, Marker, _) :-
    format(string(Msg), "no marker % @~w in ~w", [Marker, File]),
    throw(error(existence_error(marker, Marker), context(marker_line/3, Msg))).

%   given(+RuleFile, +X, +Y, +Extra): RuleFile loaded, the robot at (X, Y) at t = 100 s, plus
%   the snapshot keys in Extra.
given(File, X, Y, Extra) :-
    load_rules(File),
    Base = _{time: 100, map: "../../maps/example/apriori.yaml", robot_pose: [X, Y, 0]},
    put_dict(Extra, Base, Snapshot),
    snapshot(Snapshot).

%   decided_at(+File, ?Param, ?Value, +Marker): Param = Value, decided by the rule at Marker.
decided_at(File, P, V, Marker) :-
    marker_line(File, Marker, Line),
    once(decision(P, V, L)),
    assertion(L == Line).

%   by_default(?Param, ?Value): no rule decided Param; Value is its schema default.
by_default(P, V) :-
    once(decision(P, V, L)),
    assertion(L == 0),
    ctxsar_schema:parameter(P, _, _, Default, _),
    assertion(V == Default).

by_rule(P, V) :- once(decision(P, V, L)), L > 0.

		 /*******************************
		 *       FIRST APPLICABLE       *
		 *******************************/

:- begin_tests(first_applicable).

fa('rules/first_applicable.pl').

test(lints_clean) :-
    fa(F), lint_errors(F, Ms), assertion(Ms == []).

test(first_rule_wins_in_hard_zone) :-
    fa(F), given(F, 25, 17, _{}),
    decided_at(F, max_speed, lowSpeed, hard_slow).
test(second_rule_where_first_fails) :-
    fa(F), given(F, 5, 17, _{}),
    decided_at(F, max_speed, highSpeed, known_fast).
test(fallback_where_no_earlier_rule_holds) :-
    fa(F), given(F, 35, 17, _{}),
    decided_at(F, max_speed, mediumSpeed, fallback).
%   The rule at hard_victims loses max_speed to an earlier rule but still decides dist_weight.
test(a_rule_decides_its_other_parameters) :-
    fa(F), given(F, 5, 17, _{}),
    decided_at(F, dist_weight, lowDistWeight, hard_victims).
%   max_jog's only rule is the last one of the file.
test(per_parameter_not_per_rule) :-
    fa(F), given(F, 25, 17, _{}),
    decided_at(F, max_jog, highJog, fallback).
test(parameter_no_rule_decides_keeps_default) :-
    fa(F), given(F, 5, 3, _{}),
    by_default(dist_weight, highDistWeight),
    by_default(motion_planner, coarsePlanner).
test(exactly_one_decision_per_parameter) :-
    fa(F), given(F, 25, 17, _{}),
    findall(P, decision(P, _), Ps),
    findall(P, ctxsar_schema:parameter(P, _, _, _, cycle), Expected),
    assertion(Ps == Expected).

:- end_tests(first_applicable).

		 /*******************************
		 *       FUNCTION NOTATION      *
		 *******************************/

:- begin_tests(functions).

fn('rules/functions.pl').

test(lints_clean) :-
    fn(F), lint_errors(F, Ms), assertion(Ms == []).

test(bang_equal_holds) :-
    fn(F), given(F, 5, 3, _{}), by_rule(multi_photo, on).
test(bang_equal_fails_on_equal_value) :-
    fn(F), given(F, 25, 3, _{}), by_default(multi_photo, off).
test(bang_equal_unknown_zone) :-
    fn(F), given(F, 35, 3, _{}), by_default(multi_photo, off).
test(backslash_equal_holds) :-
    fn(F), given(F, 5, 10, _{}), by_rule(scan_match, off).
test(backslash_equal_fails_on_equal_value) :-
    fn(F), given(F, 5, 3, _{}), by_default(scan_match, on).

test(time_minus_5_stalled) :-
    fn(F), given(F, 5, 3, _{stalls: [[94, 96]]}), by_rule(expl_enabled, false).
test(time_minus_5_not_stalled) :-
    fn(F), given(F, 5, 3, _{stalls: [[98, null]]}), by_default(expl_enabled, true).
test(time_minus_10_battery_dropped) :-
    fn(F), given(F, 5, 3, _{battery: [[85, 0.8], [95, 0.4]]}), by_rule(max_jog, lowJog).
test(time_minus_10_battery_already_low) :-
    fn(F), given(F, 5, 3, _{battery: [[85, 0.4], [95, 0.3]]}), by_default(max_jog, mediumJog).

test(helper_with_function_notation) :-
    fn(F), given(F, 5, 3, _{plan: [[25, 3]]}), by_rule(max_speed, lowSpeed).
test(helper_with_bang_equal) :-
    fn(F), given(F, 5, 3, _{plan: [[6, 3]]}), by_rule(max_speed, highSpeed).
test(helpers_without_plan) :-
    fn(F), given(F, 5, 3, _{}), by_default(max_speed, mediumSpeed).

test(user_function_holds) :-
    fn(F), given(F, 5, 3, _{}), by_rule(mob_weight, lowMobWeight).
test(user_function_other_value) :-
    fn(F), given(F, 5, 10, _{}), by_default(mob_weight, highMobWeight).
test(user_function_of_a_function_far) :-
    fn(F), given(F, 5, 3, _{current_victim: 1, detections: [_{id: 1, pos: [10, 3]}]}),
    by_rule(take_snapshot, true).
test(user_function_of_a_function_near) :-
    fn(F), given(F, 5, 3, _{current_victim: 1, detections: [_{id: 1, pos: [6, 3]}]}),
    by_default(take_snapshot, false).

test(detected_victim_backtracks_to_second) :-
    fn(F), given(F, 5, 3, _{detections: [_{id: 1, pos: [6, 3], z: 0}, _{id: 2, pos: [7, 3], z: 1.5}]}),
    by_rule(increase_snap_distance, true).
test(detected_victim_none_elevated) :-
    fn(F), given(F, 5, 3, _{detections: [_{id: 1, pos: [6, 3], z: 0}, _{id: 2, pos: [7, 3], z: 0.4}]}),
    by_default(increase_snap_distance, false).
test(detected_victim_no_detections) :-
    fn(F), given(F, 5, 3, _{}),
    by_default(increase_snap_distance, false).

test(pose_history_was_in_hard_zone) :-
    fn(F), given(F, 5, 3, _{pose_history: [[80, 5, 3, 0], [90, 25, 3, 0], [95, 9, 3, 0]]}),
    by_rule(dist_weight, lowDistWeight).
test(pose_history_was_in_easy_zone) :-
    fn(F), given(F, 5, 3, _{pose_history: [[85, 25, 3, 0], [90, 5, 3, 0]]}),
    by_default(dist_weight, highDistWeight).
test(pose_history_missing) :-
    fn(F), given(F, 25, 3, _{}),
    by_default(dist_weight, highDistWeight).

test(or_first_branch) :-
    fn(F), given(F, 5, 3, _{elevation: _{hole_ahead: true}}), by_rule(motion_planner, finePlanner).
test(or_second_branch) :-
    fn(F), given(F, 5, 3, _{elevation: _{big_ramp: true}}), by_rule(motion_planner, finePlanner).
test(or_neither) :-
    fn(F), given(F, 5, 3, _{elevation: _{small_ramp: true}}), by_default(motion_planner, coarsePlanner).
test(not_and_holds) :-
    fn(F), given(F, 5, 3, _{elevation: _{small_ramp: true}}), by_rule(elevation_mapper, off).
test(not_and_negated_part_true) :-
    fn(F), given(F, 5, 3, _{elevation: _{small_ramp: true}, stalls: [[90, null]]}),
    by_default(elevation_mapper, on).

:- end_tests(functions).

		 /*******************************
		 *             LINT             *
		 *******************************/

:- begin_tests(lint).

lf('rules/lint_errors.pl').

%   has_error(+Messages, +Marker, +Word): a message "Line: ..." at Marker's line mentions Word.
has_error(Ms, Marker, Word) :-
    lf(F),
    marker_line(F, Marker, Line),
    format(string(Prefix), "~d: ", [Line]),
    (   member(M, Ms), string_concat(Prefix, Rest, M), sub_string(Rest, _, _, _, Word)
    ->  true
    ;   format(user_error, "expected an error at line ~d mentioning '~w'; got ~q~n", [Line, Word, Ms]),
        fail
    ).

test(unknown_parameter) :-
    lf(F), lint_errors(F, Ms), has_error(Ms, unknown_parameter, "unknown parameter speed").
test(unknown_value) :-
    lf(F), lint_errors(F, Ms), has_error(Ms, unknown_value, "ludicrousSpeed is not a value of max_speed").
test(refused_directive) :-
    lf(F), lint_errors(F, Ms), has_error(Ms, refused_directive, "directive not allowed").
test(undefined_predicate) :-
    lf(F), lint_errors(F, Ms), has_error(Ms, undefined_predicate, "undefined predicate undefinedThing/1").
test(shadowed_rule) :-
    lf(F), lint_errors(F, Ms), has_error(Ms, shadowed, "never decides map_enabled").
test(sandbox_refuses_shell) :-
    lf(F), lint_errors(F, Ms), has_error(Ms, sandbox, "unsafe call of shell").
test(one_message_per_error) :-
    lf(F), lint_errors(F, Ms), length(Ms, N), assertion(N == 6).

test(load_rules_refuses_the_file) :-
    lf(F),
    catch(load_rules(F), E, true),
    assertion(nonvar(E)),
    E = ctxsar_error(Text),
    assertion(sub_string(Text, _, _, _, "does not validate")).
test(refused_file_leaves_last_good_rules) :-
    given('rules/first_applicable.pl', 25, 17, _{}),
    lf(F),
    catch(load_rules(F), ctxsar_error(_), true),
    decided_at('rules/first_applicable.pl', max_speed, lowSpeed, hard_slow).

:- end_tests(lint).

		 /*******************************
		 *      ERRORS AT EVALUATION    *
		 *******************************/

:- begin_tests(evaluation_errors).

test(rule_raising_is_caught) :-
    given('rules/raising.pl', 5, 3, _{}),
    catch(decision(max_speed, _), E, true),
    assertion(subsumes_term(error(evaluation_error(zero_divisor), _), E)).
test(raising_rule_is_located) :-
    given('rules/raising.pl', 5, 3, _{}),
    catch(decision(max_speed, _), E, true),
    nonvar(E),
    ctxsar_test:current_rules(M),
    ctxsar_rules:explain_cycle_error(M, E, 1000000, [], Kind, Line),
    marker_line('rules/raising.pl', raises, Expected),
    assertion(Kind == rule_exception),
    assertion(Line == Expected).
test(function_bad_argument_is_caught) :-
    given('rules/raising_function.pl', 5, 3, _{battery: [[90, 0.1]]}),
    catch(decision(go_to_comm, _), E, true),
    assertion(subsumes_term(error(type_error(_, soon), _), E)).
test(endless_rule_is_bounded) :-
    given('rules/looping.pl', 5, 3, _{}),
    catch(ctxsar_rules:bounded_call(decision(max_speed, _), 200000, plunit), E, true),
    assertion(E == ctxsar_limit(inferences, 200000)).
test(endless_rule_is_located) :-
    given('rules/looping.pl', 5, 3, _{}),
    ctxsar_test:current_rules(M),
    ctxsar_rules:explain_cycle_error(M, ctxsar_limit(inferences, 200000), 200000, [], Kind, Line),
    marker_line('rules/looping.pl', loops, Expected),
    assertion(Kind == inferences),
    assertion(Line == Expected).

:- end_tests(evaluation_errors).

		 /*******************************
		 *         RULE MODULES         *
		 *******************************/

%   A reload replaces the rule module; the replaced one must be removed whole, not only emptied,
%   or every reload of a long mission leaves its procedures behind (docs/reliability.md, Soak).
:- begin_tests(rule_modules).

test(a_dropped_rule_module_is_destroyed) :-
    plt_dir(Dir),
    directory_file_path(Dir, 'rules/first_applicable.pl', File),
    ctxsar_rules:load_rule_file(File, M, _),
    assertion(current_module(M)),
    ctxsar_rules:drop_rule_module(M),
    assertion(\+ current_module(M)).

:- end_tests(rule_modules).
