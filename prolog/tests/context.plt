/*  Tests of prolog/rules/context.pl, the paper's context-based system (DESIGN §2).

    Run: ctxsar rules test prolog/tests/context.plt   (ctest: plunit_context)

    The snapshots are placed on maps/example/apriori.yaml (40 m x 20 m). Its zones:
      mobility by x: [0,10) easy, [10,20) medium, [20,30) hard, >= 30 unknown;
      victims  by y: [0,7) easy, [7,14) medium, [14,20) hard; unknown wherever x >= 30.
    Zone centres used below: x 5 / 15 / 25 (easy / medium / hard mobility),
    y 3 / 10 / 17 (easy / medium / hard victims).

    A decision equal to the schema default is checked together with its rule line (> 0), so that
    a test of a rule cannot pass because no rule fired.
*/
:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(http/json)).
:- dynamic plt_dir/1.

%   given(+X, +Y, +Extra): context.pl loaded, the robot at (X, Y) at t = 100 s, plus the
%   snapshot keys in the dict Extra (they override the base ones).
given(X, Y, Extra) :-
    load_rules('../rules/context.pl'),
    Base = _{time: 100, map: "../../maps/example/apriori.yaml", robot_pose: [X, Y, 0]},
    put_dict(Extra, Base, Snapshot),
    snapshot(Snapshot).

given(X, Y) :- given(X, Y, _{}).

%   by_rule(?Param, ?Value): decided by a rule of the file, not left to the default.
by_rule(P, V) :- once(decision(P, V, Line)), Line > 0.

%   by_default(?Param, ?Value): no rule decided Param; Value is its schema default.
by_default(P, V) :- once(decision(P, V, 0)), ctxsar_schema:parameter(P, _, _, V, _).

cycle_param(P) :- ctxsar_schema:parameter(P, _, _, _, cycle).

%   A current victim (id 1) detected at (VX, VY), Z m above the ground.
victim_at(VX, VY, Z, _{current_victim: 1, detections: [_{id: 1, pos: [VX, VY], z: Z}]}).

		 /*******************************
		 *            THE FILE          *
		 *******************************/

:- begin_tests(context_file).

test(lints_clean) :-
    lint_errors('../rules/context.pl', Messages),
    assertion(Messages == []).

test(minimal_snapshot_evaluates_every_parameter) :-
    load_rules('../rules/context.pl'),
    snapshot(_{time: 0, robot_pose: [5, 3, 0], map: "../../maps/example/apriori.yaml"}),
    findall(P, decision(P, _), Ps),
    findall(P, cycle_param(P), Expected),
    assertion(Ps == Expected),
    by_rule(max_speed, highSpeed).

test(minimal_snapshot_as_json_text) :-
    load_rules('../rules/context.pl'),
    snapshot("{\"time\": 0.0, \"map\": \"../../maps/example/apriori.yaml\", \"robot_pose\": [25.0, 17.0, 0.0]}"),
    by_rule(max_speed, lowSpeed).

test(minimal_snapshot_no_frontier_invalidated) :-
    load_rules('../rules/context.pl'),
    snapshot(_{time: 0, robot_pose: [5, 3, 0], map: "../../maps/example/apriori.yaml"}),
    frontier_decision(1, invalidate_frontier, false, 0).

:- end_tests(context_file).

		 /*******************************
		 *   TABLE 3: ZONE -> WEIGHTS   *
		 *******************************/

:- begin_tests(table3).

test(easy_mobility_easy_victims) :-
    given(5, 3), by_rule(mob_weight, lowMobWeight), by_rule(vict_weight, highVictWeight).
test(easy_mobility_medium_victims) :-
    given(5, 10), by_rule(mob_weight, highMobWeight), by_rule(vict_weight, highVictWeight).
test(easy_mobility_hard_victims) :-
    given(5, 17), by_rule(mob_weight, highMobWeight), by_rule(vict_weight, medVictWeight).
test(medium_mobility_easy_victims) :-
    given(15, 3), by_rule(mob_weight, lowMobWeight), by_rule(vict_weight, medVictWeight).
test(medium_mobility_medium_victims) :-
    given(15, 10), by_rule(mob_weight, highMobWeight), by_rule(vict_weight, medVictWeight).
test(medium_mobility_hard_victims) :-
    given(15, 17), by_rule(mob_weight, highMobWeight), by_rule(vict_weight, lowVictWeight).
test(hard_mobility_easy_victims) :-
    given(25, 3), by_rule(mob_weight, highMobWeight), by_rule(vict_weight, lowVictWeight).
test(hard_mobility_medium_victims) :-
    given(25, 10), by_rule(mob_weight, highMobWeight), by_rule(vict_weight, nullVictWeight).
test(hard_mobility_hard_victims) :-
    given(25, 17), by_rule(mob_weight, highMobWeight), by_rule(vict_weight, nullVictWeight).

%   Zone boundaries: a zone starts at its lower edge (x = 10 is medium mobility, y = 14 hard
%   victims).
test(zone_lower_edges) :-
    given(10, 14), by_rule(mob_weight, highMobWeight), by_rule(vict_weight, lowVictWeight).

:- end_tests(table3).

		 /*******************************
		 *            TABLE 4           *
		 *******************************/

:- begin_tests(table4).

%   Row 1: easy mobility and easy victims.
test(row1_easy_easy, [forall(member(P-V,
        [ max_speed-highSpeed, max_jog-highJog, motion_planner-coarsePlanner,
          scan_match-on, map_enabled-true, elevation_mapper-on,
          dist_weight-highDistWeight, mob_weight-lowMobWeight, vict_weight-highVictWeight,
          multi_photo-off ]))]) :-
    given(5, 3),
    by_rule(P, V).

%   Row 2: hard mobility and hard victims.
test(row2_hard_hard, [forall(member(P-V,
        [ max_speed-lowSpeed, max_jog-lowJog, motion_planner-finePlanner,
          scan_match-off, map_enabled-false, elevation_mapper-on,
          dist_weight-lowDistWeight, mob_weight-highMobWeight, vict_weight-nullVictWeight,
          multi_photo-on ]))]) :-
    given(25, 17),
    by_rule(P, V).

%   Row 3: a stalled robot (a stall since 90 s, still going on at 100 s).
test(row3_stalled_fine_planner) :-
    given(15, 10, _{stalls: [[90, null]]}),
    by_rule(motion_planner, finePlanner).
test(row3_stalled_stops_exploration) :-
    given(15, 10, _{stalls: [[90, null]]}),
    by_rule(expl_enabled, false).
test(row3_stall_over_explores_again) :-
    given(15, 10, _{stalls: [[80, 90]]}),
    by_default(expl_enabled, true),
    by_default(motion_planner, coarsePlanner).

%   Row 4: the victim is in hard mobility and the robot is not.
test(row4_victim_in_hard_mobility_robot_not) :-
    victim_at(25, 3, 0, V),
    given(5, 3, V),
    by_rule(increase_snap_distance, true).
test(row4_robot_also_in_hard_mobility) :-
    victim_at(27, 3, 0, V),
    given(25, 3, V),
    by_default(increase_snap_distance, false).
test(row4_victim_in_easy_mobility) :-
    victim_at(6, 3, 0, V),
    given(5, 3, V),
    by_default(increase_snap_distance, false).
test(row4_detection_that_is_not_the_current_victim) :-
    given(5, 3, _{detections: [_{id: 1, pos: [25, 3], z: 0}]}),
    by_default(increase_snap_distance, false).

:- end_tests(table4).

		 /*******************************
		 *       §3: SPEED RULES        *
		 *******************************/

:- begin_tests(speed).

test(next_waypoint_hard_low_speed) :-
    given(15, 10, _{plan: [[25, 10], [27, 10]]}),
    by_rule(max_speed, lowSpeed).
test(next_waypoint_easy_high_speed) :-
    given(15, 10, _{plan: [[5, 10], [25, 10]]}),
    by_rule(max_speed, highSpeed).
test(next_waypoint_medium_keeps_default) :-
    given(15, 10, _{plan: [[16, 10]]}),
    by_default(max_speed, mediumSpeed).
test(only_the_next_waypoint_counts) :-
    given(15, 10, _{plan: [[16, 10], [25, 10]]}),
    by_default(max_speed, mediumSpeed).

%   Stalled at 95 s (T - 5), free at 100 s.
test(just_escaped_stall_medium_speed) :-
    given(15, 10, _{stalls: [[90, 96]]}),
    by_rule(max_speed, mediumSpeed).
test(just_escaped_stall_beats_easy_zone) :-
    given(5, 3, _{stalls: [[90, 96]]}),
    by_rule(max_speed, mediumSpeed).
test(stall_long_over_is_not_just_escaped) :-
    given(5, 3, _{stalls: [[80, 90]]}),
    by_rule(max_speed, highSpeed).
test(stalled_now_wins_over_just_escaped) :-
    given(5, 3, _{stalls: [[90, 96], [99, null]]}),
    by_rule(max_speed, lowSpeed).

:- end_tests(speed).

		 /*******************************
		 *      §4.2: HEURISTICS        *
		 *******************************/

:- begin_tests(heuristics).

test(invalidate_frontier_in_hard_mobility) :-
    given(5, 3, _{frontiers: [_{id: 8, pos: [24, 10]}]}),
    frontier_decision(8, invalidate_frontier, true, Line),
    assertion(Line > 0).
test(invalidate_critical_frontier) :-
    given(5, 3, _{frontiers: [_{id: 9, pos: [5.2, 3.1]}], critical: [[5, 3]]}),
    frontier_decision(9, invalidate_frontier, true, Line),
    assertion(Line > 0).
test(keep_easy_frontier) :-
    given(5, 3, _{frontiers: [_{id: 7, pos: [6, 3]}]}),
    frontier_decision(7, invalidate_frontier, false, 0).
test(keep_frontier_far_from_critical_cell) :-
    given(5, 3, _{frontiers: [_{id: 7, pos: [6, 3]}], critical: [[5, 3]]}),
    frontier_decision(7, invalidate_frontier, false, 0).
test(frontiers_decided_each_on_its_own) :-
    given(5, 3, _{frontiers: [_{id: 7, pos: [6, 3]}, _{id: 8, pos: [24, 10]}]}),
    frontier_decision(7, invalidate_frontier, false),
    frontier_decision(8, invalidate_frontier, true).

test(multi_photo_victim_in_hard_victim_zone) :-
    victim_at(5, 17, 0, V),
    given(5, 3, V),
    by_rule(multi_photo, on).
test(single_photo_victim_in_easy_victim_zone) :-
    victim_at(6, 3, 0, V),
    given(5, 3, V),
    by_rule(multi_photo, off).

test(increase_snap_distance_elevated_victim) :-
    victim_at(6, 3, 1.2, V),
    given(5, 3, V),
    by_rule(increase_snap_distance, true).
test(low_victim_no_increase_snap_distance) :-
    victim_at(6, 3, 0.3, V),
    given(5, 3, V),
    by_default(increase_snap_distance, false).

test(take_snapshot_way_to_victim_hard) :-
    victim_at(27, 10, 0, V),
    given(15, 10, V.put(plan, [[21, 10], [27, 10]])),
    by_rule(take_snapshot, true).
test(no_snapshot_way_to_victim_easy) :-
    victim_at(5, 10, 0, V),
    given(15, 10, V.put(plan, [[8, 10], [5, 10]])),
    by_default(take_snapshot, false).
test(no_snapshot_without_victim) :-
    given(15, 10, _{plan: [[21, 10]]}),
    by_default(take_snapshot, false).

test(go_to_comm_low_battery) :-
    given(15, 10, _{battery: [[80, 0.5], [90, 0.15]]}),
    by_rule(go_to_comm, true).
test(no_go_to_comm_high_battery) :-
    given(15, 10, _{battery: [[90, 0.9]]}),
    by_default(go_to_comm, false).
test(battery_sample_after_now_ignored) :-
    given(15, 10, _{battery: [[90, 0.9], [110, 0.1]]}),
    by_default(go_to_comm, false).
test(no_battery_sample_no_go_to_comm) :-
    given(15, 10),
    by_default(go_to_comm, false).

:- end_tests(heuristics).

		 /*******************************
		 *        SAFETY ORDERING       *
		 *******************************/

:- begin_tests(safety).

test(stalled_in_easy_zone, [forall(member(P-V,
        [max_speed-lowSpeed, max_jog-lowJog, motion_planner-finePlanner, expl_enabled-false]))]) :-
    given(5, 3, _{stalls: [[90, null]]}),
    by_rule(P, V).
test(hole_ahead_in_easy_zone, [forall(member(P-V,
        [max_speed-lowSpeed, max_jog-lowJog, motion_planner-finePlanner]))]) :-
    given(5, 3, _{elevation: _{small_ramp: false, big_ramp: false, hole_ahead: true}}),
    by_rule(P, V).
test(big_ramp_in_easy_zone, [forall(member(P-V,
        [max_speed-lowSpeed, motion_planner-finePlanner]))]) :-
    given(5, 3, _{elevation: _{big_ramp: true}}),
    by_rule(P, V).
test(small_ramp_in_easy_zone) :-
    given(5, 3, _{elevation: _{small_ramp: true}}),
    by_rule(max_speed, mediumSpeed).
test(hard_next_waypoint_in_easy_zone) :-
    given(9, 3, _{plan: [[21, 3]]}),
    by_rule(max_speed, lowSpeed).
test(easy_next_waypoint_in_hard_zone) :-
    given(21, 3, _{plan: [[9, 3]]}),
    by_rule(max_speed, lowSpeed).
test(stalled_beats_just_escaped_and_easy_waypoint) :-
    given(9, 3, _{stalls: [[90, 96], [98, null]], plan: [[8, 3]]}),
    by_rule(max_speed, lowSpeed).

:- end_tests(safety).

		 /*******************************
		 *          UNKNOWN ZONE        *
		 *******************************/

:- begin_tests(unknown_zone).

test(keeps_every_default, [forall(cycle_param(P))]) :-
    given(35, 10),
    by_default(P, _).
test(unknown_frontier_kept) :-
    given(35, 10, _{frontiers: [_{id: 4, pos: [36, 10]}]}),
    frontier_decision(4, invalidate_frontier, false, 0).

:- end_tests(unknown_zone).

		 /*******************************
		 *   THE SHIPPED EXAMPLE SNAPSHOT *
		 *******************************/

%   maps/example/snapshot_hard_zone.json: the robot in hard/hard at (25, 17), the next waypoint
%   hard, an elevated current victim (3) in hard/hard, frontiers in easy (7), hard (8) and
%   critical (9) places, a stall that ended 16 s ago, battery 0.70. Its map is relative to the
%   snapshot's folder, so it is re-rooted here.
:- prolog_load_context(directory, Dir), retractall(plt_dir(_)), assertz(plt_dir(Dir)).

example_snapshot :-
    plt_dir(Dir),
    directory_file_path(Dir, '../../maps/example/snapshot_hard_zone.json', File),
    setup_call_cleanup(open(File, read, In), json_read_dict(In, Dict0), close(In)),
    put_dict(map, Dict0, "../../maps/example/apriori.yaml", Dict),
    load_rules('../rules/context.pl'),
    snapshot(Dict).

:- begin_tests(shipped_example).

test(hard_zone_snapshot, [forall(member(P-V,
        [ max_speed-lowSpeed, max_jog-lowJog, motion_planner-finePlanner,
          scan_match-off, map_enabled-false, multi_photo-on,
          increase_snap_distance-true, take_snapshot-true,
          mob_weight-highMobWeight, vict_weight-nullVictWeight ]))]) :-
    example_snapshot,
    by_rule(P, V).
test(hard_zone_snapshot_defaults, [forall(member(P-V,
        [ go_to_comm-false, expl_enabled-true ]))]) :-
    example_snapshot,
    by_default(P, V).
test(hard_zone_snapshot_frontiers, [forall(member(F-V, [7-false, 8-true, 9-true]))]) :-
    example_snapshot,
    frontier_decision(F, invalidate_frontier, V).

:- end_tests(shipped_example).
