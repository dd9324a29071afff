/*  Support for plunit tests of rule files, run by `ctxsar rules test FILE.plt...`.

    A test loads a rule file, gives a snapshot, and checks decisions:

        :- begin_tests(table3).
        test(easy_easy) :-
            load_rules('../rules/context.pl'),
            snapshot(_{time: 10, robot_pose: [5, 3, 0], map: "../../maps/example/apriori.yaml"}),
            decision(mob_weight, lowMobWeight).
        :- end_tests(table3).

    Relative paths are resolved against the folder of the test file. The snapshot is a dict in
    the JSON shape of DESIGN §3.3 (or the JSON text itself).
*/
:- module(ctxsar_test,
          [ load_rules/1,           % +File
            snapshot/1,             % +DictOrJsonText
            decision/2,             % ?Param, ?Value
            decision/3,             % ?Param, ?Value, ?Line (0 for the default)
            frontier_decision/3,    % +FrontierId, ?Param, ?Value
            frontier_decision/4,    % +FrontierId, ?Param, ?Value, ?Line
            lint_errors/2,          % +File, -Messages
            run_test_file/2         % +File, -Passed
          ]).
:- use_module(library(http/json)).
:- use_module(library(plunit)).
:- use_module(ctxsar_rules).

%   decision/2,3 and frontier_decision/3,4 run within the reasoner's default bound of 200000
%   inferences, so a runaway rule fails its test instead of hanging the run.

:- dynamic current_rules/1, test_dir/1.

resolve(File, Abs) :-
    (   test_dir(Dir) -> true ; working_directory(Dir, Dir) ),
    absolute_file_name(File, Abs, [relative_to(Dir)]).

%!  load_rules(+File) is det.
%   Compiles a rule file for the following decisions. Throws ctxsar_error(Message) listing the
%   errors when the file does not validate.
load_rules(File) :-
    resolve(File, Abs),
    load_rule_file(Abs, M, Diags),
    (   memberchk(diag(error, _, _), Diags)
    ->  drop_rule_module(M),
        findall(Line-Msg, member(diag(error, Line, Msg), Diags), Errors),
        format(string(Text), "~w does not validate: ~q", [Abs, Errors]),
        throw(ctxsar_error(Text))
    ;   forall(retract(current_rules(Old)), drop_rule_module(Old)),
        assertz(current_rules(M))
    ).

%!  lint_errors(+File, -Messages) is det.
%   The error messages of a rule file, each "Line: Message" ([] when it is clean).
lint_errors(File, Messages) :-
    resolve(File, Abs),
    load_rule_file(Abs, M, Diags),
    drop_rule_module(M),
    findall(Text, ( member(diag(error, Line, Msg), Diags), format(string(Text), "~d: ~w", [Line, Msg]) ), Messages).

%!  snapshot(+Snapshot) is det.
%   Makes Snapshot (a dict, or JSON text) the snapshot the functions read on this thread.
snapshot(Dict) :-
    is_dict(Dict), !,
    with_output_to(string(Text), json_write_dict(current_output, Dict, [width(0)])),
    snapshot(Text).
snapshot(Text) :-
    (   test_dir(Dir) -> true ; working_directory(Dir, Dir) ),
    ctxsar_fn:'$set_snapshot'(Text, Dir).

rules(M) :-
    (   current_rules(M) -> true
    ;   throw(ctxsar_error("no rules loaded: call load_rules(File) first"))
    ).

decision(P, V) :- decision(P, V, _).
decision(P, V, Line) :-
    rules(M),
    bounded_call(cycle(M, false, Ds), 200000, test),
    (   nonvar(P) -> memberchk(d(P, V, Line, _), Ds) ; member(d(P, V, Line, _), Ds) ).

frontier_decision(F, P, V) :- frontier_decision(F, P, V, _).
frontier_decision(F, P, V, Line) :-
    rules(M),
    bounded_call(frontier_cycle(M, false, [F], [f(F, Ds)]), 200000, test),
    (   nonvar(P) -> memberchk(d(P, V, Line, _), Ds) ; member(d(P, V, Line, _), Ds) ).

%!  run_test_file(+File, -Passed) is det.
%   Loads one .plt file, runs its tests, unloads it. Passed is true or false; a file that does
%   not load cleanly fails.
run_test_file(File, Passed) :-
    absolute_file_name(File, Abs),
    file_directory_name(Abs, Dir),
    retractall(test_dir(_)),
    assertz(test_dir(Dir)),
    nb_setval(ctxsar_load_errors, 0),
    setup_call_cleanup(
        asserta((user:message_hook(_, error, _) :- count_load_error, fail), Ref),
        catch(load_files(Abs, [if(true)]), E, (print_message(error, E), count_load_error)),
        erase(Ref)),
    nb_getval(ctxsar_load_errors, Errors),
    (   Errors > 0
    ->  format(user_error, "~w: ~d error(s) while loading the test file~n", [Abs, Errors]),
        Passed = false
    ;   run_tests -> Passed = true
    ;   Passed = false
    ),
    catch(unload_file(Abs), _, true),
    forall(retract(current_rules(M)), drop_rule_module(M)).

count_load_error :-
    nb_getval(ctxsar_load_errors, N0),
    N is N0 + 1,
    nb_setval(ctxsar_load_errors, N).
