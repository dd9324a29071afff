% Sleeps without inferences: refused at load (neither bound could stop it).
if sleep(30) then max_speed = highSpeed.
