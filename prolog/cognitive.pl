:- module(cognitive,
          [ start_mission/3,            % +Agent, +Goals, +Options
            tick/4,                     % +Agent, +Percept, +Situation, -Command
            mission_state/2,            % +Agent, -State
            mission_log/2,              % +Agent, -Events
            end_mission/1,              % +Agent
            meta_rule_doc/2             % ?Name, ?Text
          ]).
:- use_module(instinctive, [decide/5]).
:- use_module(library(lists), [member/2, nth0/3, reverse/2, select/3]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2, domain_error/2]).

/** <module> Cognitive level: meta-rules that switch goals and knowledge bases

The cognitive level of the paper's Concurrent Autonomous Agent.  Each tick
the reactive level reports a percept and the situation; this module asks
the instinctive level (instinctive:decide/5) for a behaviour with the KB
of the current goal, then applies *meta-rules* over that conclusion and
the situation: a meta-rule may advance the mission to its next goal,
switch to another knowledge base (to escape), make the robot wait, or
take a detour.  When a meta-rule switches KB, the instinctive level is
asked again with the new KB before the behaviour is executed.

A *mission* is an agenda of goals, each `goal(Name, KB)`: reach the
target called Name with knowledge base KB.  The escape KB is learned by
the same pipeline as the goal KBs, with its own task (`escape`): leave the
not-safe zone for the safe zone without collision.

Modes:

  - `go`: pursue the current goal with its KB;
  - `wait`: hold still while a moving obstacle clears the collision zone;
  - `escape`: use the escape KB, with the percept of the escape point,
    until the robot is safe;
  - `detour(Side, Left)`: follow the closest obstacle's boundary, keeping
    it on one Side (`left` or `right`), for at most Left more ticks.

Every switch is logged with the meta-rule that fired (mission_log/2).

The percept is the list of facts of the rules (instinctive.pl); the
situation is a list of:

  - `tick(T)`: the tick number;
  - `danger_quadrants(N)`: how many quadrants hold an obstacle in the
    not-safe zone or closer;
  - `closest(M)`: `moving` or `static`, the closest obstacle;
  - `approaching(B)`: `true` if the closest obstacle moves towards the robot;
  - `progress(B)`: `true` if the robot is closer to the current goal than
    ever before while pursuing it;
  - `obstacle(direction, D)`: the compass direction of the closest obstacle;
  - `escape(Percept)`: the percept with the escape point as its target.
*/

:- dynamic
    agenda/2,             % Agent, [goal(Name, KB)|...]
    mode/2,               % Agent, Mode
    setting/3,            % Agent, Key, Value
    counter/3,            % Agent, Name, Value
    last_zone/2,          % Agent, Zone
    log_entry/4.          % Agent, Tick, MetaRule, What

%!  start_mission(+Agent, +Goals, +Options) is det.
%
%   Start (or restart) the mission of Agent, an atom naming the robot.
%   Goals is a non-empty list of goal(Name, KB).  Options:
%
%     - escape_kb(KB): the KB of the escape task (default: none; then
%       the meta-rules that escape wait instead);
%     - surround_quadrants(N): surrounded when obstacles are in the
%       not-safe zone in N or more quadrants (default 3);
%     - stop_patience(T): give up waiting after T ticks of stop (15);
%     - oscillation_window(W): W ticks without progress, with changes
%       of zone (safe, not-safe, collision), is an oscillation; 3W ticks
%       without progress, whatever the zones, is `stuck` (24);
%     - detour_ticks(T): the longest detour (40).

start_mission(Agent, Goals, Options) :-
    must_be(atom, Agent),
    must_be(list, Goals),
    (   Goals == []
    ->  domain_error(non_empty_mission, Goals)
    ;   true
    ),
    forall(member(G, Goals), must_be_goal(G)),
    option(escape_kb(Escape), Options, none),
    option(surround_quadrants(SQ), Options, 3),
    option(stop_patience(SP), Options, 15),
    option(oscillation_window(OW), Options, 24),
    option(detour_ticks(DT), Options, 40),
    must_be(between(1, 4), SQ),
    must_be(positive_integer, SP),
    must_be(positive_integer, OW),
    must_be(positive_integer, DT),
    (   Escape == none
    ->  true
    ;   must_be(atom, Escape)
    ),
    end_mission(Agent),
    assertz(agenda(Agent, Goals)),
    assertz(mode(Agent, go)),
    forall(member(K-V, [escape_kb-Escape, surround_quadrants-SQ, stop_patience-SP,
                        oscillation_window-OW, detour_ticks-DT]),
           assertz(setting(Agent, K, V))),
    reset_counters(Agent).

must_be_goal(goal(Name, KB)) :-
    atom(Name), atom(KB),
    !.
must_be_goal(G) :-
    domain_error(goal(name, kb), G).

%!  end_mission(+Agent) is det.
%
%   Forget everything about Agent's mission.

end_mission(Agent) :-
    retractall(agenda(Agent, _)),
    retractall(mode(Agent, _)),
    retractall(setting(Agent, _, _)),
    retractall(counter(Agent, _, _)),
    retractall(last_zone(Agent, _)),
    retractall(log_entry(Agent, _, _, _)).

reset_counters(Agent) :-
    retractall(counter(Agent, failed_side, _)),
    retractall(counter(Agent, stop_ticks, _)),
    retractall(counter(Agent, flat_ticks, _)),
    retractall(counter(Agent, flips, _)),
    assertz(counter(Agent, stop_ticks, 0)),
    assertz(counter(Agent, flat_ticks, 0)),
    assertz(counter(Agent, flips, 0)).

%!  mission_state(+Agent, -State) is det.
%
%   State = state(Mode, Goals): the current mode and the goals still to
%   reach (the first is the current one).

mission_state(Agent, state(Mode, Goals)) :-
    mode(Agent, Mode),
    agenda(Agent, Goals).

%!  mission_log(+Agent, -Events) is det.
%
%   Events is the list of event(Tick, MetaRule, What) of every switch so
%   far, oldest first.

mission_log(Agent, Events) :-
    findall(event(T, M, W), log_entry(Agent, T, M, W), Events).

%!  tick(+Agent, +Percept, +Situation, -Command) is det.
%
%   One cycle of the cognitive level.  Command is
%   command(Action, Advance, KB, RuleId, CF, Mode, Events):
%
%     - Action: a compass action, or `stop` (hold still);
%     - Advance: `true` if the current goal was reached this tick (the
%       reactive level then pursues the next goal), else `false`;
%     - KB, RuleId, CF: the instinctive decision behind Action (RuleId is
%       `detour` for a detour move);
%     - Mode: the mode after this tick;
%     - Events: the event(MetaRule, What) switches made this tick.
%
%   When the last goal is reached, Advance is `true`, Action `stop` and
%   the mode becomes `done`.  Raises existence_error(mission, Agent) for
%   an agent with no mission, and a domain_error for a percept without
%   robot(zone, Z) or a situation without tick(T), before changing
%   anything.

tick(Agent, Percept, Situation, Command) :-
    must_be(list, Percept),
    must_be(list, Situation),
    (   mode(Agent, _)
    ->  true
    ;   existence_error(mission, Agent)
    ),
    (   memberchk(robot(zone, _), Percept)
    ->  true
    ;   domain_error(percept_with_zone, Percept)
    ),
    (   memberchk(tick(T0), Situation), integer(T0)
    ->  true
    ;   domain_error(situation_with_tick, Situation)
    ),
    (   mode(Agent, done)
    ->  Command = command(stop, false, none, none, 0.0, done, [])
    ;   update_counters(Agent, Percept, Situation),
        mode(Agent, Mode0),
        cycle(Agent, Percept, Situation, Mode0, 0, [], Fired, Decision, Mode, Advance),
        set_mode(Agent, Mode),
        memberchk(tick(T), Situation),
        reverse(Fired, Events),
        forall(member(event(M, W), Events), assertz(log_entry(Agent, T, M, W))),
        Decision = decision(Action, KB, Rule, CF),
        Command = command(Action, Advance, KB, Rule, CF, Mode, Events)
    ).

set_mode(Agent, Mode) :-
    retractall(mode(Agent, _)),
    assertz(mode(Agent, Mode)).

%   cycle(+Agent, +Percept, +Situation, +Mode0, +Round, +Fired0, -Fired,
%         -Decision, -Mode, -Advance)
%
%   Ask the instinctive level in Mode0, then fire the first meta-rule
%   that applies.  A meta-rule that changes the mode makes the cycle run
%   again (at most three rounds), so that the behaviour executed comes
%   from the KB of the new mode.  A meta-rule fires at most once a tick.

cycle(Agent, Percept, Situation, Mode0, Round, Fired0, Fired, Decision, Mode, Advance) :-
    instinct(Agent, Mode0, Percept, Situation, Decision0),
    (   Round < 3,
        meta_rule(Name, Agent, Percept, Situation, Mode0, Decision0, Mode1, Effect),
        \+ memberchk(event(Name, _), Fired0)
    ->  apply_effect(Effect, Agent, What, Advance1),
        Fired1 = [event(Name, What)|Fired0],
        (   Advance1 == true
        ->  Fired = Fired1, Mode = Mode1, Advance = true,
            Decision = decision(stop, KB0, Rule0, CF0),
            Decision0 = decision(_, KB0, Rule0, CF0)
        ;   Round1 is Round + 1,
            cycle(Agent, Percept, Situation, Mode1, Round1, Fired1, Fired, Decision, Mode, Advance)
        )
    ;   behaviour(Agent, Percept, Situation, Mode0, Decision0, Mode, Decision),
        Fired = Fired0,
        Advance = false
    ).

%   instinct(+Agent, +Mode, +Percept, +Situation, -Decision)
%
%   The instinctive level's decision in Mode: decision(Action, KB, Rule, CF).
%   In escape mode the escape KB is asked with the escape percept, and
%   the collision band counts as the inner not-safe zone (the escape KB
%   knows how to move away from the closest obstacle there; its own
%   collision rule would only say stop).

instinct(Agent, escape, _Percept, Situation, decision(A, KB, R, CF)) :-
    setting(Agent, escape_kb, KB),
    KB \== none,
    memberchk(escape(EP0), Situation),
    !,
    collision_as_not_safe(EP0, EP),
    decide_or_stop(KB, EP, A, CF, R).
instinct(Agent, _Mode, Percept, _Situation, decision(A, KB, R, CF)) :-
    current_goal(Agent, goal(_, KB)),
    decide_or_stop(KB, Percept, A, CF, R).

decide_or_stop(KB, Percept, A, CF, R) :-
    (   decide(KB, Percept, A, CF, R)
    ->  true
    ;   A = stop, CF = 0.0, R = no_rule
    ).

collision_as_not_safe(P0, P) :-
    (   select(robot(zone, collision), P0, robot(zone, not_safe), P1)
    ->  P = P1
    ;   P = P0
    ).

current_goal(Agent, Goal) :-
    agenda(Agent, [Goal|_]).

%   behaviour(+Agent, +Percept, +Situation, +Mode0, +Decision0, -Mode, -Decision)
%
%   The behaviour to execute when no meta-rule switched: the instinctive
%   decision, except in a detour, where the robot follows the closest
%   obstacle's boundary.

behaviour(_Agent, Percept, Situation, detour(Side, Left), Decision0, Mode, Decision) :-
    memberchk(robot(zone, Z), Percept),
    Z \== collision,
    memberchk(obstacle(direction, OD), Situation),
    !,
    tangent(OD, Side, Dir),
    Decision0 = decision(_, KB, _, CF),
    Decision = decision(Dir, KB, detour, CF),
    Left1 is Left - 1,
    Mode = detour(Side, Left1).
behaviour(_, _, _, Mode, decision(A0, KB, R, CF), Mode, decision(A, KB, R, CF)) :-
    movement(A0, A).

%   movement(+Conclusion, -Action): success and stop both hold the robot.
movement(success, stop) :- !.
movement(A, A).

%!  meta_rule_doc(?Name, ?Text) is nondet.
%
%   A one-line description of each meta-rule, in priority order.

meta_rule_doc(goal_reached,
              'the KB concludes success: the goal is reached, pursue the next one').
meta_rule_doc(escape_done,
              'escaping and the escape KB concludes success (safe): back to the goal''s KB').
meta_rule_doc(surrounded,
              'obstacles in the not-safe zone in enough quadrants: switch to the escape KB').
meta_rule_doc(evade,
              'the KB says stop and the closest obstacle is static or approaching: escape').
meta_rule_doc(give_up_waiting,
              'waiting and stop has lasted stop_patience ticks: escape').
meta_rule_doc(wait_for_mover,
              'the KB says stop and the closest obstacle moves but not towards us: wait').
meta_rule_doc(cleared,
              'waiting and the KB no longer says stop: go on').
meta_rule_doc(oscillation,
              'no progress for oscillation_window ticks while changing zone (safe, not-safe, collision): detour').
meta_rule_doc(stuck,
              'no progress for three oscillation windows, whatever the zones: detour').
meta_rule_doc(detour_done,
              'in a detour and the obstacle is no longer between the robot and its goal, or the detour is used up: go on').

%   meta_rule(?Name, +Agent, +Percept, +Situation, +Mode, +Decision, -NewMode, -Effect)
%
%   The meta-rules, in priority order (the first that holds fires).
%   Effect is advance(KB) (next goal), switch(From, To) (a change of KB
%   or mode) or detour_end(Side, KB) (back to the goal's KB after a
%   detour, which starts the watch for oscillation afresh).

meta_rule(goal_reached, Agent, _, _, Mode, decision(success, KB, _, _), NewMode, advance(KB)) :-
    Mode \== escape,
    (   agenda(Agent, [_, _|_])
    ->  NewMode = go
    ;   NewMode = done
    ).
meta_rule(escape_done, Agent, _, _, escape, decision(success, KB, _, _), go,
          switch(KB, GoalKB)) :-
    current_goal(Agent, goal(_, GoalKB)).
meta_rule(surrounded, Agent, _, Situation, Mode, decision(_, KB, _, _), escape,
          switch(KB, EscapeKB)) :-
    Mode \== escape,
    setting(Agent, escape_kb, EscapeKB), EscapeKB \== none,
    setting(Agent, surround_quadrants, K),
    memberchk(danger_quadrants(N), Situation),
    N >= K.
meta_rule(evade, Agent, _, Situation, Mode, decision(stop, KB, _, _), escape,
          switch(KB, EscapeKB)) :-
    Mode \== escape,
    setting(Agent, escape_kb, EscapeKB), EscapeKB \== none,
    (   memberchk(closest(static), Situation)
    ->  true
    ;   memberchk(approaching(true), Situation)
    ).
meta_rule(give_up_waiting, Agent, _, _, wait, decision(stop, KB, _, _), escape,
          switch(KB, EscapeKB)) :-
    setting(Agent, escape_kb, EscapeKB), EscapeKB \== none,
    setting(Agent, stop_patience, P),
    counter(Agent, stop_ticks, S),
    S >= P.
meta_rule(wait_for_mover, _, _, _, Mode, decision(stop, KB, _, _), wait, switch(KB, wait)) :-
    Mode \== wait, Mode \== escape.
meta_rule(cleared, _, _, _, wait, decision(A, KB, _, _), go, switch(wait, KB)) :-
    A \== stop.
meta_rule(oscillation, Agent, Percept, Situation, go, decision(_, KB, _, _), detour(Side, Ticks),
          switch(KB, detour(Side))) :-
    setting(Agent, oscillation_window, W),
    counter(Agent, flat_ticks, F), F >= W,
    counter(Agent, flips, Flips), Flips >= 2,
    setting(Agent, detour_ticks, Ticks),
    memberchk(obstacle(direction, OD), Situation),
    memberchk(target(direction, GD), Percept),
    detour_side(Agent, OD, GD, Side).
meta_rule(stuck, Agent, Percept, Situation, go, decision(_, KB, _, _), detour(Side, Ticks),
          switch(KB, detour(Side))) :-
    setting(Agent, oscillation_window, W),
    counter(Agent, flat_ticks, F), F >= 3 * W,
    setting(Agent, detour_ticks, Ticks),
    memberchk(obstacle(direction, OD), Situation),
    memberchk(target(direction, GD), Percept),
    detour_side(Agent, OD, GD, Side).
meta_rule(detour_done, Agent, Percept, Situation, detour(Side, Left), decision(_, KB, _, _), go,
          detour_end(Side, KB)) :-
    (   path_clear(Percept, Situation)
    ->  true
    ;   Left =< 0,
        assertz(counter(Agent, failed_side, Side))
    ).

%   path_clear(+Percept, +Situation)
%
%   The closest obstacle no longer stands between the robot and its
%   goal: it is at least 135 degrees away from the goal's direction, or
%   at least 90 degrees away and the robot is in the safe zone.

path_clear(Percept, Situation) :-
    memberchk(robot(zone, Z), Percept),
    Z \== collision,
    memberchk(target(direction, GD), Percept),
    memberchk(obstacle(direction, OD), Situation),
    compass_gap(GD, OD, Gap),
    (   Gap >= 3
    ->  true
    ;   Z == safe,
        Gap >= 2
    ).

%   detour_side(+Agent, +ObstacleDirection, +GoalDirection, -Side)
%
%   Go round the obstacle on the side whose tangent is closer to the
%   goal's direction (left on a tie), unless a detour on that side
%   already failed for this goal: then the other side.

detour_side(Agent, OD, GD, Side) :-
    tangent(OD, left, TL),
    tangent(OD, right, TR),
    compass_gap(TL, GD, GL),
    compass_gap(TR, GD, GR),
    (   GL =< GR
    ->  Preferred = left
    ;   Preferred = right
    ),
    (   counter(Agent, failed_side, Preferred)
    ->  other_side(Preferred, Side)
    ;   Side = Preferred
    ).

compass_gap(A, B, Gap) :-
    compass_index(A, I),
    compass_index(B, J),
    D is abs(I - J) mod 8,
    Gap is min(D, 8 - D).

compass_index(Dir, I) :-
    nth0(I, [north, northeast, east, southeast, south, southwest, west, northwest], Dir),
    !.

other_side(left, right).
other_side(right, left).

%   apply_effect(+Effect, +Agent, -What, -Advance)

apply_effect(advance(KB), Agent, What, true) :-
    retract(agenda(Agent, [goal(Name, _)|Rest])),
    assertz(agenda(Agent, Rest)),
    reset_counters(Agent),
    (   Rest = [goal(Next, NextKB)|_]
    ->  format(atom(What), 'reached ~w with ~w; next goal ~w with ~w', [Name, KB, Next, NextKB])
    ;   format(atom(What), 'reached ~w with ~w; mission complete', [Name, KB])
    ).
apply_effect(switch(From, To), _Agent, What, false) :-
    format(atom(What), '~w -> ~w', [From, To]).
apply_effect(detour_end(Side, KB), Agent, What, false) :-
    set_counter(Agent, flat_ticks, 0),
    set_counter(Agent, flips, 0),
    format(atom(What), '~w -> ~w', [detour(Side), KB]).

%   update_counters(+Agent, +Percept, +Situation)
%
%   stop_ticks: consecutive ticks in the collision zone; flat_ticks:
%   ticks since the robot last got closer to its goal; flips: changes
%   between the safe, not-safe and collision zones in that time.  Only
%   progress and a new goal reset the last two: a switch of KB or mode
%   does not, so that a loop through several meta-rules (go, stop,
%   evade, escape, safe, go ...) is seen as the oscillation it is.

update_counters(Agent, Percept, Situation) :-
    memberchk(robot(zone, Z), Percept),
    (   Z == collision
    ->  bump(Agent, stop_ticks)
    ;   set_counter(Agent, stop_ticks, 0)
    ),
    (   memberchk(progress(true), Situation)
    ->  set_counter(Agent, flat_ticks, 0),
        set_counter(Agent, flips, 0)
    ;   bump(Agent, flat_ticks)
    ),
    (   last_zone(Agent, Z0), Z0 \== Z,
        memberchk(Z0, [safe, not_safe, collision]),
        memberchk(Z, [safe, not_safe, collision])
    ->  bump(Agent, flips)
    ;   true
    ),
    retractall(last_zone(Agent, _)),
    assertz(last_zone(Agent, Z)).

bump(Agent, Name) :-
    (   retract(counter(Agent, Name, V0))
    ->  V is V0 + 1
    ;   V = 1
    ),
    assertz(counter(Agent, Name, V)).

set_counter(Agent, Name, V) :-
    retractall(counter(Agent, Name, _)),
    assertz(counter(Agent, Name, V)).

%   tangent(+ObstacleDirection, +Side, -Direction)
%
%   The compass move at right angles to the direction of the obstacle,
%   keeping the obstacle on Side: on the left means turning clockwise
%   (east of a northern obstacle), on the right counter-clockwise.

tangent(OD, Side, Dir) :-
    compass_index(OD, I),
    (   Side == left
    ->  J is (I + 2) mod 8
    ;   J is (I + 6) mod 8
    ),
    compass_index(Dir, J).
