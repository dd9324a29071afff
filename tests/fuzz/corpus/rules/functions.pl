/*  The function notation of the rule language (prolog/tests/rule_language.plt).
    Each rule decides its own parameter, so that each behaviour is tested alone.
*/
:- function(zoneOf/1).
:- function(distanceTo/1).

% != (the paper's notation) and \== on function values.
if   mobility(robotPos) != hardMobility, mobility(robotPos) != unknown
then multi_photo = on.
if   victims(robotPos) \== easyIdVictims
then scan_match = off.

% Arithmetic time arguments: stalled 5 s ago, and the battery 10 s ago against now.
if   now(T), robotStalled(T - 5)
then expl_enabled = false.
if   now(T), batteryLevel(T - 10) > 0.5, batteryLevel(T) =< 0.5
then max_jog = lowJog.

% A helper predicate whose body uses the function notation (and !=).
hardFor(Pos) :- mobility(Pos) == hardMobility.
notHard(Pos) :- mobility(Pos) != hardMobility.

if   plan(_, Next), hardFor(Next)
then max_speed = lowSpeed.
if   plan(_, Next), notHard(Next)
then max_speed = highSpeed.

% User functions (:- function(Name/1) above): Name/2 is a helper, its last argument the value.
zoneOf(Pos, Mobility-Victims) :-
    mobility(Pos, Mobility),
    victims(Pos, Victims).
distanceTo(pos(X, Y), D) :-
    robotPose(pos(RX, RY), _),
    D is sqrt((X - RX)**2 + (Y - RY)**2).

if   zoneOf(robotPos) == easyMobility-easyIdVictims
then mob_weight = lowMobWeight.
% A function of a function: the distance to the current victim's position.
if   currentVictim(V), distanceTo(detectedVictimPos(V)) > 3.0
then take_snapshot = true.

% Nondeterminism: any detection, not only the first, may satisfy the condition.
if   detectedVictim(V), victimElevation(V) > 1.0
then increase_snap_distance = true.

% Where the robot was 10 s ago (pose_history).
if   now(T), robotPose(Before, T - 10), mobility(Before) == hardMobility
then dist_weight = lowDistWeight.

% and / or / not.
if   holeAhead or bigRamp
then motion_planner = finePlanner.
if   not robotStalled and smallRamp
then elevation_mapper = off.
