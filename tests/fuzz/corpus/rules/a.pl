% Test rules A: every cycle decides max_speed and mob_weight.
if true then [max_speed = highSpeed, mob_weight = lowMobWeight].
