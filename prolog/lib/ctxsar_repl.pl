/*  Interactive Prolog against a live robot (docs/live.md): the helpers a user types at
    `ctxsar run --repl` or in a client of `ctxsar run --listen`, the toplevel hook that runs each
    query on the robot's latest snapshot, and the loopback server.

    Loaded by the C++ live layer (src/context/prolog/prolog_shell.cpp), which defines the
    foreign predicates of module ctxsar_live ('$refresh'/0, '$decisions'/2, '$why'/5, ...).
    Every query typed at a prompt:
      - may use the rule language's function notation (X = mobility(robotPos));
      - reads the snapshot published last when it starts, fixed for its whole run;
      - runs in the prompt's or the client's own thread, never in the robot's loops.
*/
:- module(ctxsar_repl,
          [ param/2,            % ?Name, ?Value
            why/1,              % +Name
            why/3,              % +Name, -Rule, -Bindings
            decisions/0,
            changes/0,
            changes/1,          % +N
            status/0,
            pause/0,
            step/0,
            step/1,             % +Cycles
            resume/0,
            frontier/1,         % ?FrontierId
            live_help/0
          ]).
:- use_module(library(lists)).
:- use_module(library(socket)).
:- use_module(ctxsar_rules).

:- dynamic active/0.

%!  param(?Name, ?Value) is nondet.
%   Value is the value in force of the per-cycle parameter Name (what the robot's modules run
%   with: the decisions of the last cycle applied). Enumerates every parameter when Name is
%   unbound.
param(Name, Value) :-
    ctxsar_live:'$decisions'(_, Ps),
    (   atom(Name)
    ->  (   memberchk(p(Name, V, _, _, _), Ps)
        ->  Value = V
        ;   domain_error(parameter, Name)
        )
    ;   member(p(Name, Value, _, _, _), Ps)
    ).

%!  why(+Name) is det.
%   Prints why the parameter Name has its value: the deciding rule (file:line, or the
%   schema's default), its source line and the bindings of its condition, on the snapshot of the
%   cycle that decided it. For invalidate_frontier, one line per frontier.
why(Name) :-
    must_be(atom, Name),
    (   ctxsar_live:'$why'(Name, Value, Rule, Bindings, T)
    ->  format("~w = ~w at t = ~w s~n", [Name, Value, T]),
        (   Rule == "default"
        ->  format("  no rule applies: the schema's default~n", [])
        ;   format("  decided by ~w~n", [Rule]),
            print_rule_source(Rule),
            (   Bindings == "" -> true ; format("  bindings: ~w~n", [Bindings]) )
        )
    ;   ctxsar_live:'$why_frontiers'(Name, Fs, T)
    ->  format("~w per frontier at t = ~w s~n", [Name, T]),
        (   Fs == []
        ->  format("  no frontier in the snapshot~n", [])
        ;   forall(member(f(Id, V, R, B), Fs),
                   (   B == ""
                   ->  format("  frontier ~w: ~w (~w)~n", [Id, V, R])
                   ;   format("  frontier ~w: ~w (~w) ~w~n", [Id, V, R, B])
                   ))
        )
    ;   domain_error(parameter, Name)
    ).

%!  why(+Name, -Rule, -Bindings) is det.
%   Rule is the deciding rule's "file:line" (or "default") of the per-cycle parameter Name,
%   Bindings its condition's bindings as a string ("" for the default).
why(Name, Rule, Bindings) :-
    must_be(atom, Name),
    (   ctxsar_live:'$why'(Name, _, Rule0, Bindings0, _)
    ->  Rule = Rule0, Bindings = Bindings0
    ;   domain_error(parameter, Name)
    ).

print_rule_source(Rule) :-
    (   split_string(Rule, ":", "", Parts),
        append(FileParts, [LineS], Parts),
        number_string(Line, LineS),
        atomic_list_concat(FileParts, ':', File),
        catch(read_file_to_string(File, Text, []), _, fail),
        split_string(Text, "\n", "", Lines),
        nth1(Line, Lines, Src)
    ->  format("  ~w~n", [Src])
    ;   true
    ).

%!  decisions is det.
%   Prints the decisions in force: each per-cycle parameter's value, number and rule.
decisions :-
    ctxsar_live:'$decisions'(T, Ps),
    format("decisions in force (cycle at t = ~w s)~n", [T]),
    forall(member(p(N, V, Num, Unit, R), Ps),
           (   (   Num == none -> NumText = "-"
               ;   memberchk(Unit, ["", "1"]) -> format(string(NumText), "~w", [Num])
               ;   format(string(NumText), "~w ~w", [Num, Unit])
               ),
               format("  ~w~t~26|~w~t~42|~w~t~54|~w~n", [N, V, NumText, R])
           )).

%!  changes is det.
%!  changes(+N) is det.
%   Prints the last N (default 10) lines of the mission's decisions.jsonl: parameter changes,
%   rule reloads and failed cycles.
changes :- changes(10).
changes(N) :-
    must_be(positive_integer, N),
    ctxsar_live:'$events'(N, Lines),
    (   Lines == [] -> format("no change yet~n", []) ; true ),
    forall(member(L, Lines), format("~w~n", [L])).

%!  status is det.
%   Prints the robot's time, state (running, paused, ended), cycles and the rules in force.
status :-
    ctxsar_live:'$status'(S),
    memberchk(time-T, S), memberchk(state-St, S), memberchk(cycles-C, S),
    memberchk(rules-R, S), memberchk(generation-G, S), memberchk(mode-M, S),
    format("t = ~w s, ~w, ~w cycles, rules ~w (loaded ~w time(s)), context loop ~w~n",
           [T, St, C, R, G, M]).

%!  pause is det.
%   Parks the robot at its next context-cycle boundary and returns once it is parked.
pause :-
    ctxsar_live:'$control'(pause),
    status.

%!  step is det.
%!  step(+Cycles) is det.
%   Runs the robot for Cycles (default 1) more context periods, then parks it again.
step :- step(1).
step(N) :-
    must_be(positive_integer, N),
    ctxsar_live:'$control'(step(N)),
    status.

%!  resume is det.
%   Lets a parked robot run on.
resume :-
    ctxsar_live:'$control'(resume),
    status.

%!  frontier(?F) is nondet.
%   At a prompt no frontier is being evaluated: F enumerates the snapshot's frontiers.
frontier(F) :-
    ctxsar_fn:'$frontier'(F).

%!  live_help is det.
live_help :-
    format("~s", [
"ctxsar live robot: every query reads the snapshot published last when it starts.
  rule functions   mobility(robotPos, M), X = victims(robotPos), batteryLevel(T, L), now(T),
                   robotStalled, robotStalled(T), robotPose(P, T), plan(Cur, Next),
                   detectedVictim(V), detectedVictimPos(V, P), victimElevation(V, Z),
                   currentVictim(V), smallRamp, bigRamp, holeAhead, critical(P),
                   frontier(F), frontierPos(F, P)
  param(N, V)      the value in force of parameter N (all of them with N unbound)
  why(N)           the deciding rule, its source line and bindings (why(N, Rule, Bindings))
  decisions        every parameter in force with its number and rule
  changes, changes(N)  the last lines of decisions.jsonl (changes, reloads, failed cycles)
  status           time, running / paused / ended, cycles, rules in force
  pause, step, step(N), resume   park the robot, run N context periods, let it run
  halt. or end of input ends this prompt (at --repl: the mission, its outputs written)
"]).

		 /*******************************
		 *        TOPLEVEL HOOKS        *
		 *******************************/

:- multifile user:expand_query/4.
:- dynamic user:expand_query/4.

%   `halt.` alone ends the prompt (or the client) as end of input does; every other query runs
%   through run_query/1.
user:expand_query(Q, Q, B, B) :-
    Q == end_of_file, !.
user:expand_query(Q, end_of_file, B, B) :-
    active,
    nonvar(Q),
    ( Q == halt ; Q = halt(_) ), !.
user:expand_query(Q, ctxsar_repl:run_query(E), B, B) :-
    active,
    catch(ctxsar_rules:expand_body(Q, user, E), _, E = Q), !.

:- public run_query/1.
run_query(G) :-
    ctxsar_live:'$refresh',
    (   thread_self(main)
    ->  setup_call_cleanup(ctxsar_live:'$query'(true), G, ctxsar_live:'$query'(false))
    ;   G
    ).

%   halt/0,1 inside a longer query would end the process, robot included: refused while the
%   shell is active (the user typing `halt.` alone is handled above).
:- at_halt(ctxsar_repl:refuse_halt).
:- public refuse_halt/0.
refuse_halt :-
    active,
    Why = 'halt/0 inside a query would stop the robot: type halt. alone to end this prompt',
    catch(format(user_error, "~w~n", [Why]), _, true),
    cancel_halt(Why).

%   Signalled into the terminal's thread on Ctrl-C: stops the query only if one still runs
%   (a signal that arrives after the query ended must not hit the toplevel or the next query).
:- public interrupt_query/0.
interrupt_query :-
    (   ctxsar_live:'$query_running'
    ->  throw(ctxsar_interrupted)
    ;   true
    ).

:- multifile prolog:message//1.
prolog:message(ctxsar_interrupted) -->
    [ 'Interrupted (Ctrl-C): the query was stopped; the robot runs on' ].

%!  repl is det.
%   Runs the interactive toplevel on the calling thread's standard streams (line editing and
%   history when standard input is a terminal) until end of input or `halt.`.
repl :-
    catch('$toplevel':setup_interactive, _, true),
    format(user_error, "ctxsar live robot: type live_help. for the helpers, halt. or Ctrl-D to end the mission~n", []),
    prolog.

%!  activate is det.
%!  deactivate is det.
%   The hooks above act only while the shell lives.
:- public activate/0, deactivate/0.
activate :-
    forall(( ctxsar_rules:relation(Name/Arity),
             functor(Head, Name, Arity),
             predicate_property(ctxsar_fn:Head, defined),
             \+ predicate_property(user:Head, defined) ),
           ( @(export(Name/Arity), ctxsar_fn), @(import(ctxsar_fn:Name/Arity), user) )),
    ( active -> true ; assertz(active) ).
deactivate :- retractall(active).

		 /*******************************
		 *       LOOPBACK SERVER        *
		 *******************************/

%!  serve(+Port0, -Port) is det.
%   Listens on 127.0.0.1:Port0 (0: a free port, unified with Port) and serves each client a
%   toplevel in its own detached thread. Only the loopback interface is bound: the server has no
%   authentication. No reverse DNS lookup is made (it kills the accept thread in 9.0.4).
serve(Port0, Port) :-
    tcp_socket(Socket),
    tcp_setopt(Socket, reuseaddr),
    (   Port0 =:= 0 -> true ; Port = Port0 ),
    tcp_bind(Socket, '127.0.0.1':Port),
    tcp_listen(Socket, 5),
    thread_create(accept_loop(Socket), _, [alias(ctxsar_server), detached(true)]).

accept_loop(Socket) :-
    repeat,
    catch(( tcp_accept(Socket, Slave, _Peer),
            flag(ctxsar_client, N, N+1),
            format(atom(Alias), 'ctxsar_client_~d', [N]),
            thread_create(client(Slave), _, [alias(Alias), detached(true)]) ),
          E,
          print_message(warning, E)),
    fail.

client(Slave) :-
    tcp_open_socket(Slave, In, Out),
    set_stream(In, close_on_abort(false)),
    set_stream(Out, close_on_abort(false)),
    set_prolog_IO(In, Out, Out),
    set_stream(In, tty(true)),          % so that the toplevel prompts and asks for more answers
    set_prolog_flag(tty_control, false),
    set_stream(user_input, encoding(utf8)),
    set_stream(user_output, encoding(utf8)),
    set_stream(user_error, encoding(utf8)),
    set_stream(user_input, newline(detect)),
    set_stream(user_output, newline(dos)),
    thread_self(Me),
    catch(format(user_error,
                 "ctxsar live robot (~w): type live_help. for the helpers, halt. to leave (the robot runs on)~n",
                 [Me]), _, true),
    call_cleanup(catch(prolog, _, true),
                 ( close(In, [force(true)]), close(Out, [force(true)]) )).
