/*  Tests of prolog/rules/context_free.pl, the paper's baseline (DESIGN §2): no contextual rules,
    so every parameter keeps its schema default (prolog/lib/schema.pl) whatever the context.

    Run: ctxsar rules test prolog/tests/context_free.plt   (ctest: plunit_context_free)

    Snapshots on maps/example/apriori.yaml: (25, 17) is hard mobility and hard victims.
*/
:- use_module(library(plunit)).
:- use_module(library(lists)).

given(Extra) :-
    load_rules('../rules/context_free.pl'),
    Base = _{time: 100, map: "../../maps/example/apriori.yaml", robot_pose: [5, 3, 0]},
    put_dict(Extra, Base, Snapshot),
    snapshot(Snapshot).

cycle_param(P) :- ctxsar_schema:parameter(P, _, _, _, cycle).

%   keeps_default(+Param): Param has its schema default, and no rule decided it (line 0).
keeps_default(P) :-
    ctxsar_schema:parameter(P, _, _, Default, _),
    once(decision(P, V, Line)),
    assertion(V == Default),
    assertion(Line == 0).

%   A snapshot where context.pl would change almost everything: the robot in hard/hard, the
%   next waypoint hard, an elevated current victim in hard/hard, a hard and a critical frontier.
hard_zone(_{robot_pose: [25, 17, 0], plan: [[26, 17.5]],
            current_victim: 3, detections: [_{id: 3, pos: [27, 18.5], z: 1.2}],
            critical: [[33, 5]],
            frontiers: [_{id: 8, pos: [24, 10]}, _{id: 9, pos: [33.2, 5.1]}]}).

:- begin_tests(context_free).

test(lints_clean) :-
    lint_errors('../rules/context_free.pl', Messages),
    assertion(Messages == []).

test(schema_has_fourteen_cycle_parameters) :-
    aggregate_all(count, cycle_param(_), N),
    assertion(N == 14).

test(easy_zone_keeps_defaults, [forall(cycle_param(P))]) :-
    given(_{}),
    keeps_default(P).

test(hard_zone_keeps_defaults, [forall(cycle_param(P))]) :-
    hard_zone(S),
    given(S),
    keeps_default(P).

test(hard_zone_frontiers_kept, [forall(member(F, [8, 9]))]) :-
    hard_zone(S),
    given(S),
    frontier_decision(F, invalidate_frontier, false, 0).

test(stalled_keeps_defaults, [forall(cycle_param(P))]) :-
    given(_{stalls: [[90, null]]}),
    keeps_default(P).

test(just_escaped_stall_keeps_defaults, [forall(cycle_param(P))]) :-
    given(_{stalls: [[90, 96]]}),
    keeps_default(P).

test(low_battery_keeps_defaults, [forall(cycle_param(P))]) :-
    given(_{battery: [[90, 0.05]]}),
    keeps_default(P).

test(hazards_ahead_keep_defaults, [forall(cycle_param(P))]) :-
    given(_{elevation: _{small_ramp: true, big_ramp: true, hole_ahead: true}}),
    keeps_default(P).

test(unknown_zone_keeps_defaults, [forall(cycle_param(P))]) :-
    given(_{robot_pose: [35, 10, 0]}),
    keeps_default(P).

:- end_tests(context_free).
