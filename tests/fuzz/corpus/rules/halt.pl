% Rules that would end the process: refused by library(sandbox) at load time.
if halt then max_speed = lowSpeed.                              % expect: unsafe call of halt
if now(T), T > 1000, halt(1) then max_jog = lowJog.             % expect: unsafe call of halt
stop :- halt.                                                   % expect: unsafe call of halt
if stop then mob_weight = lowMobWeight.                         % expect: unsafe call of halt
if catch(halt, _, true) then dist_weight = lowDistWeight.       % expect: unsafe call of halt
if system:halt then scan_match = off.                           % expect: unsafe call of halt
