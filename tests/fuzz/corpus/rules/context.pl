/*  context.pl — the context-based system of Calisi et al. (Advanced Robotics 2009).

    Every parameter is decided by the FIRST rule, in file order, whose condition holds; a
    parameter no rule decides keeps its default (prolog/lib/schema.pl). The file is ordered so
    that safety wins:

      1. the robot is stalled                  (Table 4, row 3)
      2. a hazard is ahead, or the battery is low (Table 1's elevation symbols; §4.2 battery)
      3. where the robot is about to drive      (§3: the next waypoint's mobility)
      4. what to do about the victim at hand    (§4.2 heuristics; Table 4, row 4)
      5. which frontiers not to explore         (§4.2: critical zones)
      6. the robot's zone, slowest first        (Table 4, row 2; §3 just escaped a stall;
                                                 Table 4, row 1; §3 easy next waypoint; Table 3)

    so that, e.g., "hard terrain next → lowSpeed" beats "easy zone → highSpeed", a hard zone's
    lowSpeed beats "just escaped a stall → mediumSpeed", and a stall's low speed beats
    everything. docs/rules.md explains each choice. Rules marked "ctxsar" are
    this project's additions to the paper's published rules.
*/

% ---- 1. A stall -----------------------------------------------------------------------------

% Table 4, row 3: a stalled robot switches to the precise planner and stops exploring.
if   robotStalled
then [motion_planner = finePlanner, expl_enabled = false].

% ctxsar: a fine planner can only manoeuvre out slowly (§3 of the paper: "at low speed").
if   robotStalled
then [max_speed = lowSpeed, max_jog = lowJog].

% ---- 2. Hazards ahead, low battery ----------------------------------------------------------

% ctxsar: the elevation mapper sees a hole ahead (Table 1): slow down and plan precisely.
if   holeAhead
then [max_speed = lowSpeed, max_jog = lowJog, motion_planner = finePlanner].

% ctxsar: a big ramp taken fast ends the mission (Table 1's bigRamp).
if   bigRamp
then [max_speed = lowSpeed, motion_planner = finePlanner].

% §4.2: low battery — go back to a communication point to report what was found.
if   now(T), batteryLevel(T) < 0.2
then go_to_comm = true.

% ---- 3. Where the robot is about to drive (§3) ----------------------------------------------

% The next waypoint of the plan is in hard mobility: slow down before getting there.
if   now(T), robotPose(Cur, T), plan(Cur, Next), mobility(Next) == hardMobility
then max_speed = lowSpeed.

% ---- 4. The victim at hand (§4.2; Table 4, row 4) -------------------------------------------

% A possible victim in a hard victim-detection zone: photos from several points of view.
if   currentVictim(V), detectedVictimPos(V, VPos), victims(VPos) == hardIdVictims
then multi_photo = on.

% An elevated victim (more than 0.5 m above the ground): a panoramic snapshot from a distance.
if   currentVictim(V), victimElevation(V) > 0.5
then increase_snap_distance = true.

% Table 4, row 4: the victim is in hard mobility and the robot is not: photograph it from
% where the robot is, without entering (the paper's INCREASE_SNAP_RADIUS).
if   currentVictim(V), detectedVictimPos(V, VPos),
     mobility(robotPos) != hardMobility, mobility(VPos) == hardMobility
then increase_snap_distance = true.

% Moving towards a victim, the next waypoint is in hard mobility: stop and take the snapshot
% from here instead of a failure-prone drive into a difficult area.
if   currentVictim(_), now(T), robotPose(Cur, T), plan(Cur, Next), mobility(Next) == hardMobility
then take_snapshot = true.

% ---- 5. Frontiers not to explore (§4.2; asked per frontier) ---------------------------------

% A frontier in a hard mobility zone of the a priori map.
if   frontier(F), mobility(frontierPos(F)) == hardMobility
then invalidate_frontier = true.

% A frontier the elevation mapper marked critical (a hole, stairs).
if   frontier(F), critical(frontierPos(F))
then invalidate_frontier = true.

% ---- 6. The robot's zone (Table 4, rows 1-2; Table 3) ---------------------------------------

% Table 4, row 2: hard mobility, hard victims: slow and precise; the laser is corrupted by
% the tilting robot, so neither map nor scan-match. (Weights: Table 3's cell below.)
if   mobility(robotPos) == hardMobility, victims(robotPos) == hardIdVictims
then [max_speed = lowSpeed, max_jog = lowJog, motion_planner = finePlanner,
      scan_match = off, map_enabled = false, elevation_mapper = on,
      dist_weight = lowDistWeight, multi_photo = on].

% ctxsar: any hard mobility zone is driven slowly and precisely (Table 4 lists only the
% hard/hard row; the paper's text applies it to hard mobility in general).
if   mobility(robotPos) == hardMobility
then [max_speed = lowSpeed, max_jog = lowJog, motion_planner = finePlanner].

% ctxsar: a small ramp is passable, but not at top speed (after every lowSpeed rule, so that a
% small ramp never raises the speed in hard terrain).
if   smallRamp
then max_speed = mediumSpeed.

% §3: just escaped a stall. Stalled 5 s ago, free now: moderately increase the speed, not to stall again.
if   now(T), robotStalled(T - 5), \+ robotStalled(T)
then max_speed = mediumSpeed.

% Table 4, row 1: easy mobility, easy victims. (Its MOB_WEIGHT = lowMobWeight and
% VICT_WEIGHT = highVictWeight are Table 3's cell for the same zone, below; MULTI_PHOTO is
% Table 2's off.)
if   mobility(robotPos) == easyMobility, victims(robotPos) == easyIdVictims
then [max_speed = highSpeed, max_jog = highJog, motion_planner = coarsePlanner,
      scan_match = on, map_enabled = true, elevation_mapper = on,
      dist_weight = highDistWeight, multi_photo = off].

% §3: the next waypoint is in easy mobility: drive fast.
if   now(T), robotPose(Cur, T), plan(Cur, Next), mobility(Next) == easyMobility
then max_speed = highSpeed.

% Table 3: the exploration weights for each zone of the robot (mobility x victims).
if   mobility(robotPos) == easyMobility, victims(robotPos) == easyIdVictims
then [mob_weight = lowMobWeight, vict_weight = highVictWeight].
if   mobility(robotPos) == easyMobility, victims(robotPos) == mediumIdVictims
then [mob_weight = highMobWeight, vict_weight = highVictWeight].
if   mobility(robotPos) == easyMobility, victims(robotPos) == hardIdVictims
then [mob_weight = highMobWeight, vict_weight = medVictWeight].

if   mobility(robotPos) == mediumMobility, victims(robotPos) == easyIdVictims
then [mob_weight = lowMobWeight, vict_weight = medVictWeight].
if   mobility(robotPos) == mediumMobility, victims(robotPos) == mediumIdVictims
then [mob_weight = highMobWeight, vict_weight = medVictWeight].
if   mobility(robotPos) == mediumMobility, victims(robotPos) == hardIdVictims
then [mob_weight = highMobWeight, vict_weight = lowVictWeight].

if   mobility(robotPos) == hardMobility, victims(robotPos) == easyIdVictims
then [mob_weight = highMobWeight, vict_weight = lowVictWeight].
if   mobility(robotPos) == hardMobility, victims(robotPos) == mediumIdVictims
then [mob_weight = highMobWeight, vict_weight = nullVictWeight].
if   mobility(robotPos) == hardMobility, victims(robotPos) == hardIdVictims
then [mob_weight = highMobWeight, vict_weight = nullVictWeight].
