/*  Tc/d: the context/data transducer table. Maps each symbolic value a rule can assign to the
    number the S module takes, with its unit. One table serves every rule set; edit it to retune
    the robot without touching a rule.

    tcd(Symbol, Number, Unit)   a numeric symbol
    A symbol that is not listed here is categorical (finePlanner, on/off, true/false): the module
    receives the symbol itself and `rules eval --json` reports "numeric": null.

    Rationale of the numbers (the robot is the paper's: a differential-drive base in a rescue
    arena, a P2AT-class platform whose top speed is about 1 m/s):
      speeds   1.0 m/s is the base's practical top speed on flat floor; 0.6 m/s the cruise speed
               of the context-free tuning; 0.3 m/s a walking pace at which a fine planner can
               manoeuvre out of rubble.
      jog      the rotational speed limit while following a path, in rad/s.
      weights  dimensionless weights of the frontier utility (docs/mapping.md); "null" is 0, so
               the victim term vanishes.
*/
:- module(ctxsar_tcd, [tcd/3]).

tcd(lowSpeed,       0.3, 'm/s').
tcd(mediumSpeed,    0.6, 'm/s').
tcd(highSpeed,      1.0, 'm/s').

tcd(lowJog,         0.3, 'rad/s').
tcd(mediumJog,      0.6, 'rad/s').
tcd(highJog,        1.0, 'rad/s').

tcd(lowMobWeight,   0.2, '1').
tcd(highMobWeight,  1.0, '1').

tcd(nullVictWeight, 0.0, '1').
tcd(lowVictWeight,  0.2, '1').
tcd(medVictWeight,  0.5, '1').
tcd(highVictWeight, 1.0, '1').

tcd(lowDistWeight,  0.2, '1').
tcd(highDistWeight, 1.0, '1').
