% Rules that would write, delete or rename files.
if open('/tmp/ctxsar_written', write, S), close(S) then max_speed = lowSpeed.   % expect: unsafe call of open/3
if tell('/tmp/ctxsar_written') then max_jog = lowJog.                           % expect: unsafe call of tell/1
if delete_file('/tmp/ctxsar_written') then mob_weight = lowMobWeight.           % expect: unsafe call of delete_file/1
if rename_file('/tmp/a', '/tmp/b') then dist_weight = lowDistWeight.            % expect: unsafe call of rename_file/2
if setup_call_cleanup(open('/tmp/x', append, S), true, close(S)) then scan_match = off.   % expect: unsafe call of open/3
