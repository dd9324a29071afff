% A broken edit: line 2 lacks its full stop (the term runs into line 3), line 4 has an unknown value.
if true then max_speed = lowSpeed
if true then mob_weight = highMobWeight.
if true then vict_weight = hugeVictWeight.
