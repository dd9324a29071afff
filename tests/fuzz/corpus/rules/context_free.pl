/*  context_free.pl — the paper's baseline: the context-free system.

    No contextual rules. Every parameter keeps the default of prolog/lib/schema.pl, the tuning
    of the pre-existing system (Calisi et al. 2009, §5.1): coarsePlanner at mediumSpeed and
    mediumJog, highMobWeight and medVictWeight ("a good trade-off after experimental
    evaluation"), highDistWeight, a single snapshot per victim (multi_photo off), mapping,
    scan matching and the elevation mapper on, no frontier invalidated.
*/
