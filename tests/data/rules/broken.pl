% A broken edit: a syntax error on line 3 and an unknown value on line 4.
if true then max_speed = lowSpeed
if true then mob_weight = highMobWeight.
if true then vict_weight = hugeVictWeight.
