/*  wait_at_waypoint.pl -- a user meta-rule for the cognitive level of qlkb

    The robot stops for a while halfway to its first goal, as at a
    checkpoint: once it is within waypoint_reach/1 metres of the waypoint
    (the point halfway between where it started and its goal) it holds
    still for wait_ticks/1 ticks, then carries on with its KB.

        qlkb simulate --kb kbs/goto_ball_500000.pl --obstacles 0 --dynamic 0 \
            --seed 3 --meta-rules examples/wait_at_waypoint.pl

    This file is Prolog *code*: --meta-rules consults it, so its
    directives run and its clauses are compiled, as any program you run.
    (A KB, by contrast, is data and is never run.)  See docs/agent.md,
    "Your own meta-rules".
*/

:- dynamic
    waypoint/3,                 % Agent, X, Y
    held/2.                     % Agent, Ticks held so far

wait_ticks(20).
waypoint_reach(0.3).

%   Priority `first`: tried before every built-in meta-rule, so the
%   robot holds whatever the KB and the other meta-rules would do (the
%   safety shield still checks the stop).  The rule keeps the mode and
%   gives the effect hold(What), logged under wait_at_waypoint.

cognitive:user_meta_rule(first, wait_at_waypoint, Agent, _Percept, Situation,
                         Mode, _Decision, Mode, hold(What)) :-
    memberchk(tick(T), Situation),
    memberchk(robot(X, Y), Situation),
    (   T =:= 0                 % a new episode: place its waypoint
    ->  memberchk(goal(GX, GY), Situation),
        new_episode(Agent, X, Y, GX, GY)
    ;   true
    ),
    waypoint(Agent, WX, WY),
    waypoint_reach(Reach),
    (X - WX)**2 + (Y - WY)**2 =< Reach**2,
    held(Agent, N0),
    wait_ticks(Max),
    N0 < Max,
    N is N0 + 1,
    retract(held(Agent, N0)),
    assertz(held(Agent, N)),
    format(atom(What), 'waiting at the waypoint (~2f, ~2f): tick ~d of ~d',
           [WX, WY, N, Max]).

new_episode(Agent, X, Y, GX, GY) :-
    retractall(waypoint(Agent, _, _)),
    retractall(held(Agent, _)),
    WX is (X + GX) / 2,
    WY is (Y + GY) / 2,
    assertz(waypoint(Agent, WX, WY)),
    assertz(held(Agent, 0)).
