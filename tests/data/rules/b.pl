% Test rules B: the same parameters as a.pl, other values.
if true then [max_speed = lowSpeed, mob_weight = highMobWeight].
