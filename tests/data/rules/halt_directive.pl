:- initialization(halt).
if true then max_speed = lowSpeed.
