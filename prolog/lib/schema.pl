/*  The parameters the context layer sets (DESIGN §2: the paper's Table 2 plus go_to_comm).

    parameter(Name, Module, Domain, Default, Scope)
      Name     the parameter, a lower-case atom, as written in rules
      Module   the S module that takes it
      Domain   the symbols a rule may assign
      Default  what the parameter keeps when no rule sets it: the tuning of the pre-existing,
               context-free system (what context_free.pl runs with)
      Scope    cycle: decided once per context cycle;
               frontier: asked per frontier, with frontier(F) bound (invalidate_frontier)

    The clause order is the order in which a cycle decides and reports the parameters.
    This file is trusted configuration, loaded with the project's library; it is not a rule file.
*/
:- module(ctxsar_schema, [parameter/5, parameter_alias/2, value_alias/3]).

parameter(motion_planner,         navigator,      [finePlanner, coarsePlanner],                               coarsePlanner,  cycle).
parameter(max_speed,              navigator,      [lowSpeed, mediumSpeed, highSpeed],                          mediumSpeed,    cycle).
parameter(max_jog,                navigator,      [lowJog, mediumJog, highJog],                                mediumJog,      cycle).
parameter(go_to_comm,             navigator,      [true, false],                                               false,          cycle).
parameter(map_enabled,            mapper,         [true, false],                                               true,           cycle).
parameter(scan_match,             mapper,         [on, off],                                                   on,             cycle).
parameter(elevation_mapper,       mapper,         [on, off],                                                   on,             cycle).
parameter(expl_enabled,           exploration,    [true, false],                                               true,           cycle).
parameter(mob_weight,             exploration,    [lowMobWeight, highMobWeight],                               highMobWeight,  cycle).
parameter(vict_weight,            exploration,    [highVictWeight, medVictWeight, lowVictWeight, nullVictWeight], medVictWeight, cycle).
parameter(dist_weight,            exploration,    [lowDistWeight, highDistWeight],                             highDistWeight, cycle).
parameter(invalidate_frontier,    exploration,    [true, false],                                               false,          frontier).
parameter(multi_photo,            victim_manager, [on, off],                                                   off,            cycle).
parameter(take_snapshot,          victim_manager, [true, false],                                               false,          cycle).
parameter(increase_snap_distance, victim_manager, [true, false],                                               false,          cycle).

%!  parameter_alias(?Written, ?Canonical)
%   Names the paper uses outside Table 2; the linter suggests the canonical name.
parameter_alias(increase_snap_radius, increase_snap_distance).

%!  value_alias(?Parameter, ?Written, ?Canonical)
%   Values the paper's text uses outside Table 2's domains; the linter suggests the canonical one.
value_alias(vict_weight, midVictWeight, medVictWeight).
value_alias(Param, true, on)   :- member(Param, [multi_photo, scan_match, elevation_mapper]).
value_alias(Param, false, off) :- member(Param, [multi_photo, scan_match, elevation_mapper]).
value_alias(Param, on, true)   :- member(Param, [map_enabled, expl_enabled, go_to_comm, invalidate_frontier, take_snapshot, increase_snap_distance]).
value_alias(Param, off, false) :- member(Param, [map_enabled, expl_enabled, go_to_comm, invalidate_frontier, take_snapshot, increase_snap_distance]).
