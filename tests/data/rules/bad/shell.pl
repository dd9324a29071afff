% Rules that would run commands.
if shell('touch /tmp/ctxsar_shell_ran') then max_speed = lowSpeed.          % expect: unsafe call of shell
if shell('true', Status), Status == 0 then max_jog = lowJog.                % expect: unsafe call of shell
if process_create(path(true), [], []) then mob_weight = lowMobWeight.       % expect: unsafe call of
