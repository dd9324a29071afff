% Rules that would open sockets (library(socket) is autoloadable, the sandbox refuses it).
:- use_module(library(socket)).                                 % expect: directive not allowed
if tcp_connect(localhost:80, S, []), close(S) then max_speed = lowSpeed.    % expect: unsafe call of
if tcp_socket(S), tcp_close_socket(S) then max_jog = lowJog.    % expect: unsafe call of tcp_socket/1
if udp_socket(S) then mob_weight = lowMobWeight.                % expect: unsafe call of udp_socket/1
