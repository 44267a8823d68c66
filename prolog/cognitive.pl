:- module(cognitive,
          [ start_mission/3,            % +Agent, +Goals, +Options
            tick/4,                     % +Agent, +Percept, +Situation, -Command
            mission_state/2,            % +Agent, -State
            mission_log/2,              % +Agent, -Events
            mission_counters/2,         % +Agent, -Counters
            end_mission/1,              % +Agent
            goal_reached/3,             % +Agent, +GoalIndex, +Tick
            plan_route/5,               % +Agent, +Situation, +Extra, +Margin, -Result
            shield_move/5,              % +Agent, +Situation, +Action, -Safe, -Gap
            meta_rule_doc/2             % ?Name, ?Text
          ]).
:- use_module(instinctive, [decide/5]).
% Arithmetic compiled inline (no is/2 calls): the planner and the geometry are most of a tick.
:- set_prolog_flag(optimise, true).
:- use_module(library(lists), [member/2, nth0/3, reverse/2, select/3, last/2, max_list/2, append/3, list_to_set/2]).
:- use_module(library(apply), [foldl/4, exclude/3]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2, domain_error/2]).

:- discontiguous goal_expansion/2.
:- discontiguous term_expansion/2.

%   memberchk/2 is library(lists)' two calls (memberchk/2, then the C
%   search '$memberchk'/3, then a test of the tail for a partial list);
%   a tick makes some 25 of them on its percept and situation.  Here
%   the search is called directly and the rest is the same goals inline
%   (memberchk_tail/2 only for a partial list): one call instead of two.

memberchk_tail(X, Tail) :-
    memberchk(X, Tail).

%   A list written out in the clause (memberchk(Mode, [go, subgoal])) is
%   searched by the unifications themselves, in the list's order, the
%   first that succeeds committed: what memberchk/2 does, without its
%   call.  Any other list is searched by '$memberchk'/3 (below).

goal_expansion(memberchk(X, L), Goal) :-
    is_list(L), L = [_|_],
    memberchk_unifications(L, X, Goal).

memberchk_unifications([E], X, X = E) :-
    !.
memberchk_unifications([E|Es], X, ( X = E -> true ; Goal )) :-
    memberchk_unifications(Es, X, Goal).

%   The percept and the situation come in a known order (the paper's
%   percept, fact_order/1; the reactive level's situation, robot, goal and
%   obstacles first): a fact looked for at its place there is tried
%   there first, by unification.  The facts before it must each be of
%   the kind the order puts there (checked without binding anything),
%   none of which can unify with the fact looked for, so that the
%   element found is the first that unifies, as memberchk/2's.  When
%   the fact at its place is of its kind but does not unify
%   (progress(false) for progress(true)), and the list is the order's
%   whole (closed, every element of its kind, none of which can unify
%   with the fact), no element can: memberchk/2 fails, without the
%   search that would scan the list to its end to say so.  If any test
%   fails, the list is searched as ever.

fact_order([robot(zone, _), target(quadrant, _), obstacle(quadrant, _), target(direction, _)]).
fact_order([robot(_, _), goal(_, _), obstacles(_), progress(_), tick(_), danger_quadrants(_),
            closest(_), approaching(_), obstacle(direction, _), escape(_)]).

goal_expansion(memberchk(X, L), Goal) :-
    nonvar(X), var(L),
    fact_order(Order),
    append(Before, [Skeleton|After], Order),
    subsumes_term(Skeleton, X),
    \+ ( member(B, Before), \+ X \= B ),
    !,
    length(Before, K),
    length(Es, K),
    append(Es, [E|_], Prefix),
    foldl(kind_test, Es, Before, true, Tests),
    Fast = ( L = Prefix, Tests, E = X ),
    memberchk_search(X, L, Search),
    (   \+ ( member(A, After), \+ X \= A )
    ->  findall(O, fact_order(O), Orders),
        nth1(I, Orders, O1), O1 =@= Order,
        Goal = ( Fast -> true ; whole_order(I, L) -> fail ; Search )
    ;   Goal = ( Fast -> true ; Search )
    ).

goal_expansion(memberchk(X, L), Search) :-
    memberchk_search(X, L, Search).

%   kind_test(+E, +Skeleton, +Goal0, -Goal): Goal0, then E is an instance
%   of Skeleton's kind: its functor, and the atom of its first argument
%   where Skeleton has one; tested without binding E or its arguments.

kind_test(E, Skeleton, G0, ( G0, nonvar(E), E = Shape, Tests )) :-
    functor(Skeleton, Name, Arity),
    functor(Shape, Name, Arity),
    (   arg(1, Skeleton, A), atom(A)
    ->  arg(1, Shape, A1),
        Tests = (A1 == A)
    ;   Tests = true
    ).

%   whole_order(+I, +List): List is a proper list of the length of the
%   I-th fact_order/1, each element of the kind it puts there (kind_test/4), tested
%   without binding anything: one clause for each fact_order/1, made
%   when this file is compiled, and called only when the fact at its
%   place did not unify (a call costs less than the variables a test
%   written in place would add to every clause that looks a fact up).

term_expansion(whole_order_clauses, Clauses) :-
    findall((whole_order(I, L) :- is_list(L), L = Es, Tests),
            ( findall(O, fact_order(O), Orders),
              nth1(I, Orders, Order),
              length(Order, N), length(Es, N),
              foldl(kind_test, Es, Order, true, Tests) ),
            Clauses).

whole_order_clauses.

memberchk_search(X, L, ( '$memberchk'(X, L, Tail),
                         (   nonvar(Tail)
                         ->  true
                         ;   Tail = [_|_],
                             memberchk_tail(X, Tail)
                         ) )).

%   inline_goal(?Goal): a call of Goal, a predicate of one clause defined
%   above the call, is compiled as that clause's body (its head's
%   unifications, then its goals) in place of the call: for the loops
%   that call a small predicate for each element (a node's neighbours in
%   the planner, the sensed obstacles in the shield).  The same goals
%   run, without a call each.

:- discontiguous inline_goal/1.

goal_expansion(Goal, Inline) :-
    inline_goal(Goal),
    predicate_property(cognitive:Goal, number_of_clauses(1)),
    functor(Goal, Name, Arity),
    functor(Head, Name, Arity),
    clause(cognitive:Head, Body),       % the head may hold the body's first unifications
    Goal =.. [_|Args],
    Head =.. [_|Params],
    inline_args(Args, Params, Body, Inline).

inline_args([], [], Body, Body).
inline_args([A|As], [P|Ps], Body, Inline) :-
    (   var(P)
    ->  P = A,
        inline_args(As, Ps, Body, Inline)
    ;   Inline = (A = P, Inline1),
        inline_args(As, Ps, Body, Inline1)
    ).

%   distance(+X1, +Y1, +X2, +Y2, -D): the Euclidean distance, compiled
%   inline wherever it is called below.

distance(X1, Y1, X2, Y2, D) :-
    DX is X2 - X1, DY is Y2 - Y1,
    D is sqrt(DX * DX + DY * DY).

inline_goal(distance(_, _, _, _, _)).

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
    it on one Side (`left` or `right`), for at most Left more ticks;
  - `subgoal`: pursue the planned subgoal heading the agenda with the
    goal's KB;
  - `approach`: the final approach to a goal in an obstacle's collision
    band;
  - `done`, `unreachable`, `gave_up`: the mission is over, with that
    outcome (only the world decides success; the other two are the
    cognitive level's honest verdicts, with the reason as an event).

With the geometry (the `world` option) the cognitive level also
deliberates: a safety shield checks every move against the predicted
motion of the sensed obstacles (shield/6), an A* planner (plan_route/5)
turns stalls into subgoals, a verdict on each goal's first tick reports
unreachable goals at once, and every mode is watched for loops, with
escalating answers (stall_response/6) that end in `gave_up` rather than a
timeout.  See docs/agent.md.

Every switch is logged with the meta-rule that fired (mission_log/2).

The percept is the list of facts of the rules (instinctive.pl); the
situation is a list of the facts below, in any order (the reactive level
sends robot(X, Y), goal(X, Y), obstacles(Os) and progress(B) first, then
tick, danger_quadrants, closest, approaching, obstacle(direction, D) and
escape: memberchk/2 in this module tries a fact at that place first,
fact_order/1):

  - `tick(T)`: the tick number;
  - `danger_quadrants(N)`: how many quadrants hold an obstacle in the
    not-safe zone or closer;
  - `closest(M)`: `moving` or `static`, the closest obstacle;
  - `approaching(B)`: `true` if the closest obstacle moves towards the robot;
  - `progress(B)`: `true` if the robot is closer to the current goal than
    ever before while pursuing it;
  - `obstacle(direction, D)`: the compass direction of the closest obstacle;
  - `escape(Percept)`: the percept with the escape point as its target;
  - with the world option: `robot(X, Y)`, `goal(X, Y)` and `obstacles(Os)`,
    the sensed obstacles o(X, Y, R, VX, VY) near the robot.
*/

:- dynamic
    mission_store/2,      % Agent, Key of the global variable holding its counters, settings, mode and agenda
    log_entry/4.          % Agent, Tick, MetaRule, What

%!  user_meta_rule(?Priority, ?Name, +Agent, +Percept, +Situation, +Mode,
%!                 +Decision, -NewMode, -Effect) is nondet.
%
%   The extension point of the cognitive level: meta-rules of the user,
%   tried with the built-in meta-rules (meta_rule/8) each round of a
%   tick.  Priority is `first` (tried before every built-in meta-rule)
%   or `last` (after all of them); within a priority, in clause order.
%   The arguments are those of the built-in meta-rules: Percept the
%   facts of the instinctive level (towards the current target),
%   Situation the list documented above, Mode the current mode and
%   Decision = decision(Action, KB, RuleId, CF) the instinctive level's
%   decision.  Effect is one of
%
%     - hold(What): hold the robot still this tick (the shield still
%       watches); NewMode is the mode after the tick (usually Mode);
%     - switch(From, To): a change of mode to NewMode, logged as
%       `From -> To`; the instinctive level is asked again in NewMode;
%     - push_ahead(Waypoints): pursue the subgoals Waypoints, a list of
%       p(X, Y), before the goal (NewMode `subgoal`);
%     - outcome(Outcome, Reason): end the mission (NewMode `unreachable`
%       or `gave_up`, Reason an atom).
%
%   A meta-rule fires at most once a tick, and each firing is logged
%   (mission_log/2) under Name, which must differ from the built-in
%   names (meta_rule_doc/2).  The hook is multifile and dynamic: a file
%   of clauses `cognitive:user_meta_rule(...) :- ...` (`qlkb simulate
%   --meta-rules FILE`, which consults it: it is the user's code, unlike
%   a KB) or assertz/1 add rules.  See docs/agent.md.

:- multifile user_meta_rule/9.
:- dynamic user_meta_rule/9.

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
%     - detour_ticks(T): the longest detour (40);
%     - world(L, W, R, OR, Step, DT, VZ, Col, NZ): the field (L x W m),
%       the robot's radius R, the trained obstacle radius OR, one move's
%       length Step, the tick DT (s) and the zone radii.  Without it
%       (default `none`) the meta-rules that need geometry (the shield,
%       the planner, the final approach, the reachability check) are
%       off, and the situation's robot/goal/obstacles are not used;
%     - static_obstacles(Os): the static obstacles, o(X, Y, R), that the
%       planner plans around ([]);
%     - shield_horizon(H): the shield predicts moving obstacles H s ahead
%       (0.6); shield_margin(M): the least surface gap it allows (0.03 m);
%     - plan_resolution(Res): the planner's grid cell (0.1 m);
%       plan_margin(M): the surface gap its route keeps (0.08 m);
%       waypoint_reach(D): a subgoal is reached within D m (0.15);
%       plan_budget(N): plans per goal before giving up (4);
%       plan_ahead(B): plan on a goal's first tick when the straight way
%       passes a static obstacle's not-safe zone (true);
%       first_response(R): `plan` (default) or `detour`, the first
%       answer to a stall when the geometry is known;
%       progress_efficiency(E): the slow_progress threshold (0.65; 0
%       turns that watch off);
%       about_turn(D): in front of a mover, a move D degrees or more
%       from last tick's move is an about-turn for steady/7 (135);
%       final_step_spare(S): the final step must end S m inside the
%       victory zone (0.005);
%     - give_up_ticks(T): give up after T ticks without getting closer
%       to the goal than ever before (450).

start_mission(Agent, Goals, Options0) :-
    (   is_dict(Options0)                % as library(option) takes them
    ->  dict_pairs(Options0, _, Pairs),
        findall(K = V, member(K-V, Pairs), Options)
    ;   Options = Options0
    ),
    must_be(atom, Agent),
    must_be(list, Goals),
    (   Goals == []
    ->  domain_error(non_empty_mission, Goals)
    ;   true
    ),
    forall(member(G, Goals), must_be_goal(G)),
    opt(escape_kb, Options, none, Escape),
    opt(surround_quadrants, Options, 3, SQ),
    opt(stop_patience, Options, 15, SP),
    opt(oscillation_window, Options, 24, OW),
    opt(detour_ticks, Options, 40, DT),
    opt(world, Options, none, World),
    (   option(world(L, W, R, OR, Step, Tick, VZ, Col, NZ), Options)
    ->  World1 = world(L, W, R, OR, Step, Tick, VZ, Col, NZ),
        forall(member(X, [L, W, R, OR, Step, Tick, VZ, Col, NZ]), must_be_positive(X))
    ;   World1 = World
    ),
    opt(static_obstacles, Options, [], Statics),
    opt(shield_horizon, Options, 0.6, SH),
    opt(shield_margin, Options, 0.03, SM),
    opt(plan_resolution, Options, 0.1, PR),
    opt(plan_margin, Options, 0.08, PM),
    opt(waypoint_reach, Options, 0.15, WR),
    opt(plan_budget, Options, 4, PB),
    opt(give_up_ticks, Options, 450, GU),
    opt(first_response, Options, plan, FR),
    opt(plan_ahead, Options, true, PA),
    must_be(boolean, PA),
    opt(progress_efficiency, Options, 0.65, PE),
    must_be_nonneg_number(PE),
    opt(about_turn, Options, 135.0, AT),
    must_be_positive(AT),
    opt(final_step_spare, Options, 0.005, FS),
    must_be_nonneg_number(FS),
    must_be(oneof([plan, detour]), FR),
    must_be(between(1, 4), SQ),
    must_be(positive_integer, SP),
    must_be(positive_integer, OW),
    must_be(positive_integer, DT),
    must_be(list, Statics),
    forall(member(O, Statics), must_be_static(O)),
    must_be_positive(SH),
    must_be_nonneg_number(SM),
    must_be_positive(PR),
    must_be_nonneg_number(PM),
    must_be_positive(WR),
    must_be(positive_integer, PB),
    must_be(positive_integer, GU),
    (   Escape == none
    ->  true
    ;   must_be(atom, Escape)
    ),
    end_mission(Agent),
    Settings = [escape_kb-Escape, surround_quadrants-SQ, stop_patience-SP,
                oscillation_window-OW, detour_ticks-DT, world-World1,
                statics-Statics, shield-shield(SH, SM),
                plan-plan(PR, PM, WR, PB), give_up_ticks-GU,
                first_response-FR, efficiency-PE, plan_ahead-PA,
                about_turn-AT, final_step_spare-FS],
    new_counters(Agent, Settings, Goals).   % as reset_counters/1 leaves them, goal_index 0; mode go

%   opt(+Name, +Options, +Default, -Value): option/3 for Name(Value)
%   (the first Name(V) of Options, else the first Name = V, else
%   Default), without its generality: a mission starts every episode.

opt(Name, Options, Default, Value) :-
    functor(Gen, Name, 1),
    (   memberchk(Gen, Options)
    ->  arg(1, Gen, Value)
    ;   memberchk(Name = V, Options)
    ->  Value = V
    ;   Value = Default
    ).

must_be_goal(goal(Name, KB)) :-
    atom(Name), atom(KB),
    !.
must_be_goal(G) :-
    domain_error(goal(name, kb), G).

must_be_positive(X) :-
    must_be(number, X),
    (   X > 0
    ->  true
    ;   domain_error(positive_number, X)
    ).

must_be_nonneg_number(X) :-
    must_be(number, X),
    (   X >= 0
    ->  true
    ;   domain_error(non_negative_number, X)
    ).

must_be_static(o(X, Y, R)) :-
    number(X), number(Y), number(R), R > 0,
    !.
must_be_static(O) :-
    domain_error(static_obstacle(x, y, radius), O).

%!  end_mission(+Agent) is det.
%
%   Forget everything about Agent's mission.

end_mission(Agent) :-
    forall(retract(mission_store(Agent, Key)), nb_delete(Key)),
    retractall(log_entry(Agent, _, _, _)).

%   The mission's counters
%
%   The counters and flags the meta-rules keep (counter_slot/2) are one
%   term per agent, held in a global variable and changed in place with
%   nb_setarg/3: an update is O(1), and nothing is asserted or retracted
%   on a tick (the agenda and the mode change only on switches, the log
%   only on events).  Like every global variable, the store belongs to
%   the thread that started the mission; the engine of qlkb calls Prolog
%   from one thread only.  mission_counters/2 shows them.  A counter
%   that is not set holds '$unset'; failed_side holds the list of the
%   sides of the detours that failed.

counter_slot(goal_index, 1).
counter_slot(stop_ticks, 2).
counter_slot(flat_ticks, 3).
counter_slot(flips, 4).
counter_slot(stale, 5).
counter_slot(level, 6).
counter_slot(plans, 7).
counter_slot(best_wp, 8).
counter_slot(verdict, 9).
counter_slot(slow, 10).
counter_slot(window, 11).
counter_slot(ahead, 12).
counter_slot(failed_side, 13).
counter_slot(last_zone, 14).
counter_slot(last_move, 15).

%   The global variable also holds the mission's settings, one term
%   settings(...) in setting_slot/2's order, which never change during a
%   mission: setting/3 reads them (by name, or each in that order), and
%   where a clause below reads one by a name known when it is compiled,
%   the lookup is compiled inline (the goal_expansion/2 of setting/3):
%   the agent's store and an arg/3.  A mission start asserts no fact
%   per setting, and its end retracts none.

setting_slot(escape_kb, 1).
setting_slot(surround_quadrants, 2).
setting_slot(stop_patience, 3).
setting_slot(oscillation_window, 4).
setting_slot(detour_ticks, 5).
setting_slot(world, 6).
setting_slot(statics, 7).
setting_slot(shield, 8).
setting_slot(plan, 9).
setting_slot(give_up_ticks, 10).
setting_slot(first_response, 11).
setting_slot(efficiency, 12).
setting_slot(plan_ahead, 13).
setting_slot(about_turn, 14).
setting_slot(final_step_spare, 15).

%   setting(?Agent, ?Name, ?Value): the mission of Agent has the setting
%   Name = Value.

setting(Agent, Name, Value) :-
    (   var(Agent)
    ->  mission_store(Agent, _)
    ;   true
    ),
    mission_terms(Agent, _, S),
    setting_slot(Name, I),
    arg(I, S, Value).

%   The mission's handle
%
%   A tick looks the agent's store up once and passes the handle
%   '$mission'(Agent, Counters, Settings, State) where the predicates below it
%   take the agent: every counter and setting they read or change is
%   then an arg/3 of the handle, with no lookup; so are the mode and the
%   agenda, State = state(Mode, Goals, Plan), changed in place like the
%   counters (set_mode/2, set_agenda/2): a tick asserts and retracts
%   nothing.  Everything that takes the agent takes either its name or
%   its handle (counters/2, mission_terms/3, mission_state_term/2,
%   agent_name/2 and the accesses compiled inline below tell the two
%   apart); the log (log_entry/4) and the user's meta-rules always have
%   the name.

mission_handle(Agent, '$mission'(Agent, Counters, Settings, State)) :-
    mission_store(Agent, Key),          % one store an agent (start_mission/3)
    nb_getval(Key, mission(Counters, Settings, State)).

%   Compiled inline in tick/4, which looks the handle up once a tick in
%   the condition of an if-then-else: the first store found is the one
%   taken, and no choice point is left.

inline_goal(mission_handle(_, _)).

%   agent_name(+Agent, -Name): the name of the agent or of its handle.

agent_name(Agent, Name) :-
    (   nonvar(Agent), Agent = '$mission'(Name0, _, _, _)
    ->  Name = Name0
    ;   Name = Agent
    ).

%   mission_state_term(+Agent, -State): the state(Mode, Goals, Plan) of the
%   agent's store; fails for an agent with no mission.

mission_state_term(Agent, State) :-
    (   nonvar(Agent), Agent = '$mission'(_, _, _, State0)
    ->  State = State0
    ;   mission_store(Agent, Key)
    ->  nb_getval(Key, mission(_, _, State))
    ).

%   agenda(?Agent, ?Goals): the goals (and subgoals) Agent's mission
%   still pursues, the current one first.  mode(?Agent, ?Mode): its
%   mode.  (mission_state/2 gives both.)

agenda(Agent, Goals) :-
    state_arg(Agent, 2, Goals).

mode(Agent, Mode) :-
    state_arg(Agent, 1, Mode).

state_arg(Agent, I, Value) :-
    (   var(Agent)
    ->  mission_store(Agent, _)
    ;   true
    ),
    mission_state_term(Agent, State),
    arg(I, State, Value).

%   set_agenda(+Agent, +Goals), set_mode(+Agent, +Mode): change them in
%   the store (a copy, like every nb_setarg/3).

set_agenda(Agent, Goals) :-
    mission_state_term(Agent, State),
    nb_setarg(2, State, Goals).

set_mode(Agent, Mode) :-
    mission_state_term(Agent, State),
    (   State = state(Mode0, _, _), Mode0 == Mode
    ->  true
    ;   nb_setarg(1, State, Mode)
    ).

inline_goal(set_mode(_, _)).

agenda_of(Agent, Goals) :-
    mission_state_term(Agent, State),
    arg(2, State, Goals).

mode_of(Agent, Mode) :-
    mission_state_term(Agent, State),
    arg(1, State, Mode).

goal_expansion(agent_name(Agent, Name),
               (   nonvar(Agent), Agent = '$mission'(Name0, _, _, _)
               ->  Name = Name0
               ;   Name = Agent
               )).
goal_expansion(mission_state_term(Agent, State),
               (   nonvar(Agent), Agent = '$mission'(_, _, _, State)
               ->  true
               ;   mission_store(Agent, Key),
                   nb_getval(Key, mission(_, _, State))
               )).
goal_expansion(agenda_of(Agent, Goals), ( mission_state_term(Agent, State), State = state(_, Goals, _) )).
goal_expansion(mode_of(Agent, Mode), ( mission_state_term(Agent, State), State = state(Mode, _, _) )).

new_counters(Agent, Settings, Goals) :-
    atom_concat('$qlkb_cognitive_counters:', Agent, Key),
    functor(S, settings, 15),
    forall(member(Name-V, Settings), ( setting_slot(Name, I), nb_setarg(I, S, V) )),
    nb_setval(Key, mission(counters(0, 0, 0, 0, 0, 0, 0, '$unset', '$unset', '$unset', '$unset', '$unset',
                                    [], '$unset', '$unset'),
                           S, state(go, Goals, none))),
    assertz(mission_store(Agent, Key)).

counters(Agent, Counters) :-
    (   nonvar(Agent), Agent = '$mission'(_, Counters0, _, _)
    ->  Counters = Counters0
    ;   mission_store(Agent, Key)
    ->  nb_getval(Key, mission(Counters, _, _))
    ).

%   counter(+Agent, +Name, ?Value): the counter Name is set, to Value.

counter(Agent, Name, Value) :-
    counters(Agent, Counters),
    counter_slot(Name, I),
    arg(I, Counters, V),
    V \== '$unset',
    Value = V.

set_counter(Agent, Name, Value) :-
    counters(Agent, Counters),
    counter_slot(Name, I),
    nb_setarg(I, Counters, Value).

clear_counter(Agent, Name) :-
    set_counter(Agent, Name, '$unset').

bump(Agent, Name) :-
    counters(Agent, Counters),
    counter_slot(Name, I),
    arg(I, Counters, V0),
    (   V0 == '$unset'
    ->  V = 1
    ;   V is V0 + 1
    ),
    nb_setarg(I, Counters, V).

%   The counters are read and set at every tick, by name: where the
%   name is known when a clause is compiled, the access is compiled
%   inline (the slot's number found then, the store looked up once),
%   the same goals counter/3, set_counter/3 and bump/2 run.  The _in
%   forms work on the counters term itself (counters/2), for a clause
%   that updates several.

counter_in(C, Name, Value) :-
    counter_slot(Name, I), arg(I, C, V), V \== '$unset', Value = V.
set_counter_in(C, Name, Value) :-
    counter_slot(Name, I), nb_setarg(I, C, Value).
bump_in(C, Name) :-
    counter_slot(Name, I), arg(I, C, V0),
    (   V0 == '$unset' -> V = 1 ; V is V0 + 1 ),
    nb_setarg(I, C, V).

%   mission_terms(+Agent, -Counters, -Settings): the agent's store looked
%   up once, for a clause that reads several counters and settings
%   (counter_in/3, setting_in/3).

mission_terms(Agent, Counters, Settings) :-
    (   nonvar(Agent), Agent = '$mission'(_, Counters0, Settings0, _)
    ->  Counters = Counters0, Settings = Settings0
    ;   mission_store(Agent, Key)
    ->  nb_getval(Key, mission(Counters, Settings, _))
    ).
setting_in(S, Name, Value) :-
    setting_slot(Name, I), arg(I, S, Value).

%   A slot read by a known name is compiled as a unification with a
%   pattern of the term, slot_pattern/4 (settings(_, ..., Value, ..., _)):
%   the same as arg/3 for the store's terms, without a call (arg/3 is a
%   foreign predicate; a call costs as much as the unification of a
%   fifteen-argument pattern many times over).

slot_pattern(Name, I, Value, Pattern) :-
    (   Name == counters
    ->  findall(J, counter_slot(_, J), Js)
    ;   findall(J, setting_slot(_, J), Js)
    ),
    max_list(Js, Arity),
    functor(Pattern, Name, Arity),
    arg(I, Pattern, Value).

goal_expansion(setting_in(S, Name, Value), S = P) :-
    atom(Name), setting_slot(Name, I),
    slot_pattern(settings, I, Value, P).
goal_expansion(counter_in(C, Name, Value), ( C = P, V \== '$unset', Value = V )) :-
    atom(Name), counter_slot(Name, I),
    slot_pattern(counters, I, V, P).
goal_expansion(set_counter_in(C, Name, Value), nb_setarg(I, C, Value)) :-
    atom(Name), counter_slot(Name, I).
goal_expansion(bump_in(C, Name),
               ( C = P, ( V0 == '$unset' -> V = 1 ; V is V0 + 1 ), nb_setarg(I, C, V) )) :-
    atom(Name), counter_slot(Name, I),
    slot_pattern(counters, I, V0, P).
goal_expansion(counters(Agent, Counters),
               (   nonvar(Agent), Agent = '$mission'(_, Counters, _, _)
               ->  true
               ;   mission_store(Agent, Key),
                   nb_getval(Key, mission(Counters, _, _))
               )).
goal_expansion(mission_terms(Agent, Counters, Settings),
               (   nonvar(Agent), Agent = '$mission'(_, Counters, Settings, _)
               ->  true
               ;   mission_store(Agent, Key),
                   nb_getval(Key, mission(Counters, Settings, _))
               )).
%   counter_values_in(+Counters, +Pairs) and setting_values_in(+Settings,
%   +Pairs), compiled inline where Pairs is a list of Name-Value with the
%   names known: one unification of the term with a pattern that has each
%   Value at its Name's slot.  The values are as stored: a counter that is
%   not set gives '$unset' (counter_in/3 fails for it).

goal_expansion(counter_values_in(C, Pairs), C = P) :-
    slot_values_pattern(counters, Pairs, P).
goal_expansion(setting_values_in(S, Pairs), S = P) :-
    slot_values_pattern(settings, Pairs, P).

slot_values_pattern(Name, Pairs, Pattern) :-
    is_list(Pairs),
    slot_pattern(Name, 1, _, Pattern0),
    functor(Pattern0, Name, Arity),
    functor(Pattern, Name, Arity),
    forall(member(Slot-_, Pairs), atom(Slot)),
    slot_values(Pairs, Name, Pattern).

slot_values([], _, _).
slot_values([Slot-Value|Pairs], Name, Pattern) :-
    (   Name == counters
    ->  counter_slot(Slot, I)
    ;   setting_slot(Slot, I)
    ),
    arg(I, Pattern, Value),
    slot_values(Pairs, Name, Pattern).

goal_expansion(setting(Agent, Name, Value),
               ( mission_terms(Agent, _, S), S = P )) :-
    atom(Name), setting_slot(Name, I),
    slot_pattern(settings, I, Value, P).
goal_expansion(counter(Agent, Name, Value),
               ( counters(Agent, C), C = P, V \== '$unset', Value = V )) :-
    atom(Name), counter_slot(Name, I),
    slot_pattern(counters, I, V, P).
goal_expansion(set_counter(Agent, Name, Value),
               ( counters(Agent, C), nb_setarg(I, C, Value) )) :-
    atom(Name), counter_slot(Name, I).
goal_expansion(bump(Agent, Name),
               ( counters(Agent, C), C = P,
                 ( V0 == '$unset' -> V = 1 ; V is V0 + 1 ),
                 nb_setarg(I, C, V) )) :-
    atom(Name), counter_slot(Name, I),
    slot_pattern(counters, I, V0, P).

%   failed_side(+Agent, ?Side): a detour on Side failed for this goal.

failed_side(Agent, Side) :-
    counters(Agent, Counters),
    counter_slot(failed_side, I),
    arg(I, Counters, Sides),
    member(Side, Sides).

add_failed_side(Agent, Side) :-
    counters(Agent, Counters),
    counter_slot(failed_side, I),
    arg(I, Counters, Sides),
    nb_setarg(I, Counters, [Side|Sides]).

reset_counters(Agent) :-
    forall(member(C, [stop_ticks, flat_ticks, flips, stale, level, plans]),
           set_counter(Agent, C, 0)),
    forall(member(C, [best_wp, verdict, slow, window, ahead]),
           clear_counter(Agent, C)),
    set_counter(Agent, failed_side, []).

%!  mission_counters(+Agent, -Counters) is det.
%
%   Counters is the list of Name-Value of the counters and flags the
%   meta-rules keep for Agent's mission that are set (goal_index,
%   stop_ticks, flat_ticks, flips, stale, level, plans, best_wp, verdict,
%   slow, window, ahead, failed_side, last_zone, last_move).  Raises
%   existence_error(mission, Agent) for an agent with no mission.

mission_counters(Agent, Pairs) :-
    (   counters(Agent, Counters)
    ->  findall(Name-V, ( counter_slot(Name, I), arg(I, Counters, V), V \== '$unset' ), Pairs)
    ;   existence_error(mission, Agent)
    ).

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

%!  goal_reached(+Agent, +GoalIndex, +Tick) is det.
%
%   The world says that at tick Tick the robot pursues goal GoalIndex
%   (counted from 0): every goal before it is reached.  Drop the goals
%   (and their subgoals) the cognitive level had not yet seen reached,
%   and log each as world_goal_reached.  Only the world reaches goals;
%   this keeps the agenda in step with it.  A GoalIndex not ahead of the
%   mission's does nothing.

goal_reached(Agent, Index, Tick) :-
    must_be(nonneg, Index),
    must_be(integer, Tick),
    (   mode(Agent, _)
    ->  true
    ;   existence_error(mission, Agent)
    ),
    counter(Agent, goal_index, I0),
    (   I0 < Index,
        agenda(Agent, Goals),
        strip_subgoals(Goals, [goal(Name, _)|Rest])
    ->  set_agenda(Agent, Rest),
        I1 is I0 + 1,
        set_counter(Agent, goal_index, I1),
        reset_counters(Agent),
        (   Rest == []
        ->  set_mode(Agent, done)
        ;   set_mode(Agent, go)
        ),
        format(atom(What), 'the world says ~w is reached', [Name]),
        assertz(log_entry(Agent, Tick, world_goal_reached, What)),
        goal_reached(Agent, Index, Tick)
    ;   true
    ).

strip_subgoals([subgoal(_, _)|Gs], Rest) :-
    !,
    strip_subgoals(Gs, Rest).
strip_subgoals(Gs, Gs).

%   target_progress(+Agent, +Situation, +GoalProgress)
%
%   The robot got closer to its target: to the subgoal heading the
%   agenda than ever since it became the target, else to the goal.

target_progress(Agent, Situation, GoalProgress) :-
    (   agenda_of(Agent, [subgoal(X, Y)|_]),
        memberchk(robot(RX, RY), Situation)
    ->  D is sqrt((X - RX)**2 + (Y - RY)**2),
        (   counter(Agent, best_wp, B)
        ->  true
        ;   B = 1.0e10
        ),
        (   D < B - 1.0e-9
        ->  set_counter(Agent, best_wp, D)
        ;   set_counter(Agent, best_wp, B),
            fail
        )
    ;   GoalProgress == true
    ).

%   update_counters(+Agent, +Percept, +Situation)
%
%   stop_ticks: consecutive ticks in the collision zone; flat_ticks:
%   ticks since the robot last got closer to its target (the goal, or
%   the subgoal heading the agenda); flips: changes between the safe,
%   not-safe and collision zones in that time; stale: ticks since the
%   robot last got closer to its goal than ever before, whatever it
%   did.  Only progress, a new goal, the end of a detour and a response
%   to a stall reset flat_ticks and flips: a switch of KB or mode does
%   not, so that a loop through several meta-rules (go, stop, evade,
%   escape, safe, go ...) is seen as the oscillation it is.  On the
%   first tick of a goal, its verdict (clear, approach or unreachable)
%   is made (goal_verdict/3).

update_counters(Agent, Percept, Situation) :-
    memberchk(robot(zone, Z), Percept),
    counters(Agent, C),                 % the store, looked up once for the tick's updates
    (   Z == collision
    ->  bump_in(C, stop_ticks)
    ;   set_counter_in(C, stop_ticks, 0)
    ),
    (   memberchk(progress(true), Situation)
    ->  GoalProgress = true,
        set_counter_in(C, stale, 0)
    ;   GoalProgress = false,
        bump_in(C, stale)
    ),
    (   target_progress(Agent, Situation, GoalProgress)
    ->  set_counter_in(C, flat_ticks, 0),
        set_counter_in(C, flips, 0)
    ;   bump_in(C, flat_ticks)
    ),
    (   counter_in(C, last_zone, Z0), Z0 \== Z,
        memberchk(Z0, [safe, not_safe, collision]),
        memberchk(Z, [safe, not_safe, collision])
    ->  bump_in(C, flips)
    ;   true
    ),
    set_counter_in(C, last_zone, Z),
    watch_efficiency(Agent, Situation),
    (   counter_in(C, verdict, _)
    ->  true
    ;   goal_verdict(Agent, Situation, V)
    ->  set_counter_in(C, verdict, V),
        (   V \= unreachable(_),
            setting(Agent, plan_ahead, true),
            way_blocked(Agent, Situation)
        ->  set_counter_in(C, ahead, pending)
        ;   true
        )
    ;   true
    ).

%   Both are compiled inline where they are called (once a tick each).

inline_goal(target_progress(_, _, _)).
inline_goal(update_counters(_, _, _)).

%!  tick(+Agent, +Percept, +Situation, -Command) is det.
%
%   One cycle of the cognitive level.  Command is
%   command(Action, Advance, KB, RuleId, CF, Mode, Events):
%
%     - Action: a compass action, or `stop` (hold still);
%     - Advance: `true` if the KB concluded the current goal reached this
%       tick (a claim: the world decides), else `false`;
%     - KB, RuleId, CF: the instinctive decision behind Action (RuleId is
%       `detour` for a detour move, `plan` for a move towards a subgoal
%       the KB would not make, `reaim` for a move towards the goal (or
%       holding still) in place of the KB's flight from a mover (see
%       reaim/5), `final_step` for the move into the victory zone when
%       the goal is one move away (final_step/4), `approach` for the
%       final approach, `shield` for a move the shield chose instead of
%       a vetoed one, and `steady` for holding still (or keeping last
%       tick's move) instead of an about-turn in front of a mover
%       (steady/7);
%     - Mode: the mode after this tick.  `unreachable` and `gave_up` end
%       the mission with that outcome (the reason is the text of the
%       event that set it);
%     - Events: the event(MetaRule, What) switches made this tick.
%
%   When the last goal is reached, Advance is `true`, Action `stop` and
%   the mode becomes `done`.  Raises existence_error(mission, Agent) for
%   an agent with no mission, and a domain_error for a percept without
%   robot(zone, Z) or a situation without tick(T), before changing
%   anything.
%
%   With the world option, the situation may also carry `robot(X, Y)`,
%   `goal(X, Y)` (the goal's position) and `obstacles(Os)`, the sensed
%   obstacles near the robot, each o(X, Y, R, VX, VY).

tick(Agent, Percept0, Situation, Command) :-
    (   is_list(Percept0), is_list(Situation)     % the common case, without must_be/2's type dispatch
    ->  true
    ;   must_be(list, Percept0),
        must_be(list, Situation)
    ),
    (   mission_handle(Agent, H)            % the store looked up once for the tick
    ->  mode_of(H, Mode0)
    ;   existence_error(mission, Agent)
    ),
    (   memberchk(robot(zone, _), Percept0)
    ->  true
    ;   domain_error(percept_with_zone, Percept0)
    ),
    (   memberchk(tick(T), Situation), integer(T)
    ->  true
    ;   domain_error(situation_with_tick, Situation)
    ),
    (   ended(Mode0)
    ->  Command = command(stop, false, none, none, 0.0, Mode0, [])
    ;   target_percept(H, Percept0, Situation, Percept),
        update_counters(H, Percept, Situation),
        cycle(H, Percept0, Percept, Situation, Mode0, 0, [], Fired0, Decision0, Mode, Advance),
        (   Advance == false, \+ ended(Mode)
        ->  shield(H, Situation, Decision0, Decision1, Fired0, Fired1),
            steady(H, Situation, Mode, Decision1, Decision, Fired1, Fired)
        ;   Decision = Decision0, Fired = Fired0
        ),
        Decision = decision(Moved, _, _, _),
        set_counter(H, last_move, Moved),
        set_mode(H, Mode),
        (   Fired == []
        ->  Events = []
        ;   reverse(Fired, Events),
            forall(member(event(M, W), Events), assertz(log_entry(Agent, T, M, W)))
        ),
        Decision = decision(Action, KB, Rule, CF),
        Command = command(Action, Advance, KB, Rule, CF, Mode, Events)
    ).

ended(done).
ended(unreachable).
ended(gave_up).


%   cycle(+Agent, +Percept0, ?Percept, +Situation, +Mode0, +Round, +Fired0,
%         -Fired, -Decision, -Mode, -Advance)
%
%   Percept is the percept towards the current target
%   (target_percept/4), which tick/4 made for the first round (nothing
%   before it changes the agenda); a later round, after a switch, makes
%   it again.  Ask the instinctive level in Mode0, then fire the first meta-rule
%   that applies.  A meta-rule that changes the mode makes the cycle run
%   again (at most three rounds), so that the behaviour executed comes
%   from the KB of the new mode.  A meta-rule fires at most once a tick.
%   A meta-rule that ends the mission (an outcome) ends the cycle with
%   the robot holding still.

cycle(Agent, Percept0, Percept, Situation, Mode0, Round, Fired0, Fired, Decision, Mode, Advance) :-
    (   var(Percept)
    ->  target_percept(Agent, Percept0, Situation, Percept)
    ;   true
    ),
    instinct(Agent, Mode0, Percept, Situation, Decision0),
    (   Round < 3,
        any_meta_rule(Name, Agent, Percept, Situation, Mode0, Decision0, Mode1, Effect),
        \+ memberchk(event(Name, _), Fired0)
    ->  apply_effect(Effect, Agent, What, Advance1),
        Fired1 = [event(Name, What)|Fired0],
        (   Advance1 == true
        ->  Fired = Fired1, Mode = Mode1, Advance = true,
            Decision = decision(stop, KB0, Rule0, CF0),
            Decision0 = decision(_, KB0, Rule0, CF0)
        ;   ended(Mode1)
        ->  Fired = Fired1, Mode = Mode1, Advance = false,
            Decision = decision(stop, KB0, Mode1, 0.0),
            Decision0 = decision(_, KB0, _, _)
        ;   Effect = hold(_)                    % a user meta-rule holds the robot
        ->  Fired = Fired1, Mode = Mode1, Advance = false,
            Decision = decision(stop, KB0, Name, CF0),
            Decision0 = decision(_, KB0, _, CF0)
        ;   Round1 is Round + 1,
            cycle(Agent, Percept0, _, Situation, Mode1, Round1, Fired1, Fired, Decision, Mode, Advance)
        )
    ;   behaviour(Agent, Percept, Situation, Mode0, Decision0, Mode, Decision),
        Fired = Fired0,
        Advance = false
    ).

%   any_meta_rule(?Name, +Agent, +Percept, +Situation, +Mode, +Decision,
%                 -NewMode, -Effect)
%
%   The meta-rules in priority order: the user's `first` ones, the
%   built-in ones, the user's `last` ones (user_meta_rule/9).  A user
%   meta-rule whose effect or new mode is not one it may give is an
%   error naming it, not a silent failure.

any_meta_rule(Name, Agent, Percept, Situation, Mode, Decision, NewMode, Effect) :-
    agent_name(Agent, AgentName),       % the user's meta-rules see the robot's name
    (   user_meta_rule(first, Name, AgentName, Percept, Situation, Mode, Decision, NewMode, Effect),
        user_effect_checked(Name, NewMode, Effect)
    ;   (   quiet_tick(Mode, Agent, Situation, Decision, Names)
        ->  member(Name, Names)         % the meta-rules a quiet tick does not refute
        ;   true
        ),
        meta_rule(Name, Agent, Percept, Situation, Mode, Decision, NewMode, Effect)
    ;   user_meta_rule(last, Name, AgentName, Percept, Situation, Mode, Decision, NewMode, Effect),
        user_effect_checked(Name, NewMode, Effect)
    ).

user_effect_checked(Name, NewMode, Effect) :-
    (   atom(Name), \+ meta_rule_doc(Name, _),
        ground(NewMode), user_mode(NewMode),
        ground(Effect), user_effect(Effect, NewMode)
    ->  true
    ;   domain_error(user_meta_rule(name, new_mode, effect), user_meta_rule(Name, NewMode, Effect))
    ).

user_mode(go).
user_mode(wait).
user_mode(escape).
user_mode(subgoal).
user_mode(approach).
user_mode(detour(Side, Left)) :- memberchk(Side, [left, right]), integer(Left).
user_mode(unreachable).
user_mode(gave_up).

user_effect(hold(What), _) :- atom(What).
user_effect(switch(_, _), _).
user_effect(push_ahead(WPs), subgoal) :- is_list(WPs), WPs \== [], forall(member(W, WPs), W = p(_, _)).
user_effect(outcome(_, Reason), Mode) :- atom(Reason), ended(Mode).

%   target_percept(+Agent, +Percept0, +Situation, -Percept)
%
%   The percept towards the current target.  While a subgoal heads the
%   agenda, the target's quadrant and compass direction are those of
%   the subgoal, seen from the robot (the zone and the obstacle's
%   quadrant do not depend on the target); unless the goal itself is
%   reached (victory), which only the goal's percept can say.

target_percept(Agent, P0, Situation, P) :-
    agenda_of(Agent, [subgoal(X, Y)|_]),
    \+ memberchk(robot(zone, victory), P0),
    memberchk(robot(RX, RY), Situation),
    !,
    DX is X - RX, DY is Y - RY,
    (   P0 = [Zone, target(quadrant, _), Obstacle, target(direction, _)]
    ->  region(DX, DY, Q),                  % the paper's percept: the two facts in place
        compass(DX, DY, D),
        P = [Zone, target(quadrant, Q), Obstacle, target(direction, D)]
    ;   target_percept_facts(P0, DX, DY, P)
    ).
target_percept(_, P, _, P).

target_percept_facts(P0, DX, DY, P) :-
    (   memberchk(target(sector, _), P0)    % a KB of eight sectors (qlkb train --sectors 8)
    ->  sector8(DX, DY, S),
        replace_fact(target(sector, _), target(sector, S), P0, P1)
    ;   region(DX, DY, Q),
        replace_fact(target(quadrant, _), target(quadrant, Q), P0, P1)
    ),
    compass(DX, DY, D),
    replace_fact(target(direction, _), target(direction, D), P1, P).

replace_fact(Old, New, P0, P) :-
    (   select(Old, P0, New, P1)
    ->  P = P1
    ;   P = P0
    ).

decide_or_stop(KB, Percept, A, CF, R) :-
    (   decide(KB, Percept, A, CF, R)
    ->  true
    ;   A = stop, CF = 0.0, R = no_rule
    ).

current_goal(Agent, Goal) :-
    agenda_of(Agent, Goals),
    strip_subgoals(Goals, [Goal|_]).

%   Both are compiled inline where a tick calls them (inline_goal/1).

inline_goal(decide_or_stop(_, _, _, _, _)).
inline_goal(current_goal(_, _)).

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

collision_as_not_safe(P0, P) :-
    (   select(robot(zone, collision), P0, robot(zone, not_safe), P1)
    ->  P = P1
    ;   P = P0
    ).

%   behaviour(+Agent, +Percept, +Situation, +Mode0, +Decision0, -Mode, -Decision)
%
%   The behaviour to execute when no meta-rule switched: the instinctive
%   decision, except one move from the victory zone, where the robot
%   takes the safe step into it (final_step/4); in a detour, where the
%   robot follows the closest obstacle's boundary; in the final
%   approach, where it moves straight
%   towards the goal (the shield keeps its clearance); and towards a
%   subgoal, where a KB move more than 45 degrees off the subgoal's
%   direction, or into a wall the robot touches, or a stop, is replaced
%   by the move towards it (`plan`):
%   the route already keeps clear of the static obstacles, and a KB
%   torn between two obstacles of the route (east, west, east, ...)
%   would not follow it.

behaviour(Agent, _, Situation, Mode, decision(A0, KB, _, CF), Mode, decision(D, KB, final_step, CF)) :-
    memberchk(Mode, [go, subgoal, wait]),
    final_step(Agent, Situation, A0, D),
    !.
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
behaviour(_Agent, Percept, _, approach, decision(_, KB, _, CF), approach,
          decision(D, KB, approach, CF)) :-
    memberchk(target(direction, D), Percept),
    !.
behaviour(Agent, Percept, Situation, subgoal, decision(A0, KB, R, CF), subgoal, Decision) :-
    memberchk(target(direction, D), Percept),
    !,
    (   A0 \== stop, A0 \== success,
        compass_turn(A0, D, Gap), Gap =< 1,
        \+ walled(Agent, Situation, A0)
    ->  Decision = decision(A0, KB, R, CF)
    ;   Decision = decision(D, KB, plan, CF)
    ).
behaviour(Agent, Percept, Situation, go, decision(A0, KB, _, CF), go,
          decision(D, KB, reaim, CF)) :-
    reaim(Agent, Percept, Situation, A0, D),
    !.
behaviour(_, _, _, Mode, decision(A0, KB, R, CF), Mode, decision(A, KB, R, CF)) :-
    movement(A0, A).

%   final_step(+Agent, +Situation, +Move, -Step)
%
%   With the geometry, when the goal is within one move of the victory
%   zone: Move, the KB's, does not bring the robot's centre within the
%   victory zone (rad_vz, less the final_step_spare setting, 5 mm, to
%   spare for a rolling ball), but
%   Step does, and the shield finds it safe (the largest predicted gap
%   of those that do).  The robot then takes the last step instead of
%   holding still or stepping round a mover next to the goal: only the
%   world says the goal is reached, and it does so on the robot's
%   position after the move.

final_step(Agent, Situation, A0, D) :-
    setting(Agent, world, World),
    World = world(_, _, _, _, Step, _, VZ, _, _),
    memberchk(robot(RX, RY), Situation),
    memberchk(goal(GX, GY), Situation),
    abs(GX - RX) =< VZ + Step + 1.0e-9,         % first: the goal's far along an axis, most ticks
    abs(GY - RY) =< VZ + Step + 1.0e-9,         % (the distance is no less than either, to an ulp)
    distance(RX, RY, GX, GY, DG),
    DG =< VZ + Step,
    setting(Agent, final_step_spare, Spare),
    Reach is VZ - Spare,
    To = to(World, RX, RY, GX, GY, Step, Reach),
    \+ steps_into(To, A0),
    (   memberchk(obstacles(Os), Situation), Os \== []
    ->  shield_context(Agent, World, RX, RY, Os, Ctx)
    ;   Ctx = none                              % no obstacle sensed: gap 1.0e9
    ),
    moves(Moves),
    final_steps(Moves, To, Ctx, Steps),
    keysort(Steps, [_-D|_]).

%   final_steps(+Moves, +To, +Context, -Steps): NG-Mv for each Mv of
%   Moves, in their order, that steps into the victory zone
%   (steps_into/2) and that the shield finds safe, NG the negated gap.

final_steps([], _, _, []).
final_steps([Mv|Mvs], To, Ctx, Steps) :-
    (   steps_into(To, Mv),
        (   Ctx == none
        ->  G = 1.0e9
        ;   shield_gap(Ctx, Mv, true, G)
        )
    ->  NG is -G,
        Steps = [NG-Mv|Steps1]
    ;   Steps = Steps1
    ),
    final_steps(Mvs, To, Ctx, Steps1).

%   steps_into(+To, +Move): Move (a compass move, not into a wall the
%   robot touches) ends within Reach of the goal, To being
%   to(World, RX, RY, GX, GY, Step, Reach): the world setting, the
%   robot, the goal, the step length.

steps_into(to(World, RX, RY, GX, GY, Step, Reach), Move) :-
    move_vector(Move, UX, UY),
    Move \== stop,
    \+ walled_vector(World, RX, RY, UX, UY),
    PX is RX + UX * Step, PY is RY + UY * Step,
    distance(PX, PY, GX, GY, D),
    D =< Reach.

%   reaim(+Agent, +Percept, +Situation, +Move, -Direction)
%
%   With the geometry, in go: the KB's Move flees a moving obstacle (the
%   closest obstacle moves, and Move is 90 degrees or more off the goal's
%   direction) although the move straight at the goal, Direction, is
%   safe by a wider margin than the shield's -- its predicted least gap
%   over the shield's horizon is at least the collision band's surface
%   gap (rad_col less the trained obstacle radius and the robot's,
%   0.07 m; the shield's gaps are between surfaces) -- and the straight
%   way to the goal stays out of every static obstacle's not-safe zone.
%   The robot then heads for the goal: the mover has passed, or will
%   pass, without coming near, and a 16-state KB that steps back from
%   every mover in its not-safe zone would be pushed along by it.

reaim(Agent, Percept, Situation, A0, D) :-
    A0 \== stop, A0 \== success,
    memberchk(target(direction, D0), Percept),
    compass_turn(A0, D0, Gap), Gap >= 2,       % first: the cheaper test, and 1 KB move in 16 passes it
    memberchk(obstacles(Sensed), Situation),
    once(( member(o(_, _, _, VX, VY), Sensed), \+ (VX =:= 0, VY =:= 0) )),   % a mover sensed
    setting(Agent, world, World),
    World = world(_, _, R, OR, _, _, _, Col, NZ),
    memberchk(robot(RX, RY), Situation),
    memberchk(goal(GX, GY), Situation),
    setting(Agent, statics, Os),
    Wide is Col - OR,
    Band is Wide - R,
    line_clear(RX, RY, GX, GY, Os, Wide),
    Zone is NZ - OR,
    exclude(holds_robot(RX, RY, Zone), Os, Far),
    line_clear(RX, RY, GX, GY, Far, Zone),
    shield_context(Agent, World, RX, RY, Sensed, Ctx),
    reaim_levels(D0, Levels),
    reaim_pick(Levels, Ctx, Band, D),
    D \== A0.

%   reaim_pick(+Levels, +Context, +Band, -Move): the re-aim's move: of the
%   moves that keep Band of surface gap (G) and do not head into a wall
%   the robot touches, the one least turned off the goal's direction D0
%   -- D0 itself, then its two neighbours, then stop, then the two at 90
%   degrees (reaim_levels/2: each level's moves in moves/1's order) --
%   and of those of the same level the one with the largest G, the first
%   in that order of those with the same G.  Fails if none keeps Band.
%   The levels are looked at in turn and the gaps of a level are computed
%   only if no move of the levels before keeps Band: the first of the
%   candidates sorted by k(Level, -G) (keysort/2, stable) without the
%   gaps of the levels after it, each a fold over the sensed obstacles.
%   (Every candidate's turn is within the KB's move's, which turns 90
%   degrees or more off D0: reaim/5.)

reaim_pick([Level|Levels], Ctx, Band, D) :-
    (   level_best(Level, Ctx, Band, none, b(_, D0))
    ->  D = D0
    ;   reaim_pick(Levels, Ctx, Band, D)
    ).

level_best([], _, _, Best, Best).
level_best([Mv|Mvs], Ctx, Band, Best0, Best) :-
    (   move_vector(Mv, UX0, UY0),
        clip_move(Ctx, UX0, UY0, UX, UY),
        UX =:= UX0, UY =:= UY0,                 % not into a wall the robot touches
        vector_gap(Ctx, UX, UY, _, G),
        G >= Band,
        (   Best0 = b(G0, _)
        ->  G > G0
        ;   true
        )
    ->  Best1 = b(G, Mv)
    ;   Best1 = Best0
    ),
    level_best(Mvs, Ctx, Band, Best1, Best).

%   steady(+Agent, +Situation, +Mode, +Decision0, -Decision, +Fired0, -Fired)
%
%   No about-turn in front of a mover.  With the geometry, in go or
%   subgoal, while a moving obstacle is sensed: a move that turns
%   about_turn degrees (135) or more from the move made last tick (south after north,
%   southwest after northeast, ...) is replaced by holding still, if the
%   shield finds holding still safe, else by last tick's move again, if
%   that keeps the collision band's surface gap (rad_col less the two
%   radii) from every sensed obstacle over the shield's horizon and does
%   not run into a wall.  The rule becomes `steady`; when the move was
%   the shield's replacement, its veto's text says so.  A KB torn
%   between stepping back from a mover and heading for the goal (or a
%   shield vetoing one way, then the other) would go back and forth in
%   front of the mover: two steps for nothing each time, until a stall
%   watch answers.  A mover moves on; a robot that keeps out of its way,
%   without turning about, lets it clear the way.  After holding still
%   the next move is free (no about-turn from `stop`), so the robot never
%   holds for long on this rule.

steady(Agent, Situation, Mode, decision(A, KB, Rule, CF), Decision, Fired0, Fired) :-
    ( Mode == go -> true ; Mode == subgoal ),
    A \== stop,
    counter(Agent, last_move, A0), A0 \== stop,
    compass_turn(A, A0, Turn),
    setting(Agent, about_turn, About), Turn * 45 >= About,
    mover_sensed(Situation),
    steady_move(Agent, Situation, A0, Move),
    !,
    Decision = decision(Move, KB, steady, CF),
    (   Rule == shield, Fired0 = [event(shield, What0)|Rest]
    ->  format(atom(What), '~w; then ~w (steady: no about-turn from ~w)', [What0, Move, A0]),
        Fired = [event(shield, What)|Rest]
    ;   Fired = Fired0
    ).
steady(_, _, _, Decision, Decision, Fired, Fired).

steady_move(Agent, Situation, _, stop) :-
    shield_move(Agent, Situation, stop, true, _),
    !.
steady_move(Agent, Situation, A0, A0) :-
    \+ walled(Agent, Situation, A0),
    setting(Agent, world, world(_, _, R, OR, _, _, _, Col, _)),
    shield_move(Agent, Situation, A0, _, G),
    G >= Col - OR - R.

%   mover_sensed(+Situation): a moving obstacle is among the sensed ones.

mover_sensed(Situation) :-
    memberchk(obstacles(Sensed), Situation),
    member(o(_, _, _, VX, VY), Sensed), \+ (VX =:= 0, VY =:= 0),
    !.

%   walled(+Agent, +Situation, +Move): the robot touches a wall and Move
%   heads into it, so that the reactive level's clipping leaves only its
%   component along the wall (a diagonal) or nothing (a straight move).

walled(Agent, Situation, Move) :-
    setting(Agent, world, World),
    memberchk(robot(RX, RY), Situation),
    move_vector(Move, UX0, UY0),
    walled_vector(World, RX, RY, UX0, UY0).

%   walled_vector(+World, +RX, +RY, +UX0, +UY0): walled/3 for the unit
%   vector (UX0, UY0) of the robot at (RX, RY), World the world setting.

walled_vector(world(L, W, R, _, _, _, _, _, _), RX, RY, UX0, UY0) :-
    wall_clip(UX0, RX, R, L, UX),
    wall_clip(UY0, RY, R, W, UY),
    ( UX =\= UX0 ; UY =\= UY0 ),
    !.

%   movement(+Conclusion, -Action): success and stop both hold the robot.
movement(success, stop) :- !.
movement(A, A).

%!  meta_rule_doc(?Name, ?Text) is nondet.
%
%   A one-line description of each meta-rule, in priority order (then
%   the shield, which checks the move chosen, and the world's report).

meta_rule_doc(goal_reached,
              'the KB concludes success in the victory zone: the goal is reached, pursue the next one').
meta_rule_doc(false_claim,
              'the KB concludes success outside the victory zone: a false claim, logged; the goal stays and the robot holds').
meta_rule_doc(unreachable_goal,
              'the goal''s victory zone is inside the obstacles'' contact band, or no route reaches it: unreachable').
meta_rule_doc(give_up,
              'no step closer to the goal for give_up_ticks ticks, whatever was tried: gave_up').
meta_rule_doc(escape_done,
              'escaping and the escape KB concludes success (safe): back to the goal''s KB').
meta_rule_doc(subgoal_reached,
              'a subgoal is within waypoint_reach, or the way to the next target stays out of every static obstacle''s not-safe zone: pop it').
meta_rule_doc(subgoal_blocked,
              'an obstacle now stands on the current subgoal: plan the route again').
meta_rule_doc(final_approach,
              'the goal lies in an obstacle''s collision band and is near: approach it straight, shielded').
meta_rule_doc(surrounded,
              'obstacles in the not-safe zone in enough quadrants: switch to the escape KB').
meta_rule_doc(evade,
              'the KB says stop and the closest obstacle is static, or approaching with no shield watching: escape').
meta_rule_doc(give_up_waiting,
              'waiting and stop has lasted stop_patience ticks: escape').
meta_rule_doc(wait_for_mover,
              'the KB says stop and the closest obstacle moves but not towards us: wait').
meta_rule_doc(cleared,
              'waiting and the KB no longer says stop: go on').
meta_rule_doc(plan_ahead,
              'on a goal''s first tick, the straight way to it passes a static obstacle''s collision band, or a not-safe zone the robot is not in: plan the route at once (with plan_ahead)').
meta_rule_doc(oscillation,
              'no progress for oscillation_window ticks while changing zone (safe, not-safe, collision): escalate (detour, then plan, then give up)').
meta_rule_doc(stuck,
              'no progress for three oscillation windows, whatever the zones and the mode: escalate (detour, then plan, then give up)').
meta_rule_doc(slow_progress,
              'pursuing the goal or a subgoal, and over the last oscillation_window ticks the robot got closer to it by less than progress_efficiency of the way it could have made: escalate').
meta_rule_doc(detour_done,
              'in a detour and the obstacle is no longer between the robot and its goal, or the detour is used up: go on').
meta_rule_doc(shield,
              'the move chosen would bring a sensed obstacle within shield_margin in shield_horizon: veto it, take the best safe move').
meta_rule_doc(world_goal_reached,
              'the world reports the goal reached (not a meta-rule: keeps the agenda in step)').

%   meta_rule(?Name, +Agent, +Percept, +Situation, +Mode, +Decision, -NewMode, -Effect)
%
%   The meta-rules, in priority order (the first that holds fires).
%   Effect is advance(KB) (next goal), switch(From, To) (a change of KB
%   or mode), detour_end(Side, KB) (back to the goal's KB after a
%   detour, which starts the watch for oscillation afresh), escalate(E)
%   (a response to a stall: E is detour(KB, Side), push(Waypoints) or
%   outcome(O, Reason)), outcome(O, Reason) (the mission ends),
%   pop_subgoal, replace(Waypoints), approach or false_claim(KB, Rule, Zone)
%   (the KB claimed success where the percept is not the victory zone).
%   Every tick tries them all until one holds, and most fail: a body's
%   tests come in the order that refutes soonest, the one that most
%   often fails first (the surrounding quadrants, the stall counters,
%   the verdict), the modes after (the same conjunction of tests without
%   effects, so the same answers; 1,000 instructions an agent-tick less
%   for the surrounded meta-rule alone).

%   A meta-rule's effect (its head's last argument) is unified when its
%   body has succeeded, not on entry: the caller (any_meta_rule/8) asks
%   with the effect unbound, and most ticks every meta-rule fails, each
%   having built its effect's term for nothing.  The clauses read as
%   written; the one below moves each effect that is a term to the end
%   of its body (the same answers: the body does not read the effect).

term_expansion((meta_rule(N, A, P, S, M, D, NM, E0) :- B),
               (meta_rule(N, A, P, S, M, D, NM, E) :- B, E = E0)) :-
    nonvar(E0).

meta_rule(goal_reached, Agent, Percept, _, Mode, decision(success, KB, _, _), NewMode, advance(KB)) :-
    Mode \== escape,
    memberchk(robot(zone, victory), Percept),
    (   agenda_of(Agent, Gs), strip_subgoals(Gs, [_, _|_])
    ->  NewMode = go
    ;   NewMode = done
    ).
meta_rule(false_claim, _, Percept, _, Mode, decision(success, KB, Rule, _), Mode,
          false_claim(KB, Rule, Zone)) :-
    Mode \== escape,
    memberchk(robot(zone, Zone), Percept),
    Zone \== victory.
meta_rule(unreachable_goal, Agent, _, _, _, _, unreachable,
          outcome(unreachable, Reason)) :-
    counter(Agent, verdict, unreachable(Reason)).
meta_rule(give_up, Agent, _, _, _, _, gave_up, outcome(gave_up, Reason)) :-
    setting(Agent, give_up_ticks, G),
    counter(Agent, stale, S), S >= G,
    format(atom(Reason), 'no step closer to the goal in ~w ticks', [S]).
meta_rule(escape_done, Agent, _, _, escape, decision(success, KB, _, _), Mode,
          switch(KB, GoalKB)) :-
    current_goal(Agent, goal(_, GoalKB)),
    pursue_mode(Agent, Mode).
meta_rule(subgoal_reached, Agent, _, Situation, Mode, _, NewMode, pop_subgoal) :-
    agenda_of(Agent, [subgoal(X, Y), Next|_]),
    memberchk(robot(RX, RY), Situation),
    setting(Agent, plan, plan(_, _, Reach0, _)),
    memberchk(goal(GX, GY), Situation),
    distance(X, Y, GX, GY, ToGoal),
    ToGoal > 1.0e-6,                     % a subgoal on the goal: only the world reaches it
    Reach is min(Reach0, ToGoal),
    distance(RX, RY, X, Y, DW),
    (   DW =< Reach
    ->  true
    ;   target_point(Next, Situation, NX, NY),
        setting(Agent, world, world(_, _, _, OR, _, _, _, _, NZ)),
        Clear is NZ - OR,
        plan_obstacles(Agent, Situation, Os),
        line_clear(RX, RY, NX, NY, Os, Clear),
        movers_leave_way(Agent, Situation, RX, RY, NX, NY)
    ),
    (   memberchk(Mode, [go, subgoal])
    ->  (   Next = subgoal(_, _) -> NewMode = subgoal ; NewMode = go )
    ;   NewMode = Mode
    ).
meta_rule(subgoal_blocked, Agent, _, Situation, Mode, _, NewMode, replace(WPs)) :-
    agenda_of(Agent, [subgoal(X, Y)|_]),
    memberchk(goal(GX, GY), Situation),
    \+ (X =:= GX, Y =:= GY),                % the goal itself is not moved round a mover
    memberchk(obstacles(Sensed), Situation),
    setting(Agent, world, world(_, _, R, _, _, _, _, _, _)),
    setting(Agent, plan, plan(_, PM, _, _)),
    member(o(OX, OY, OR, VX, VY), Sensed),
    \+ (VX =:= 0, VY =:= 0),
    distance(X, Y, OX, OY, DB),
    DB < OR + R + PM,
    !,
    movers_as_obstacles(Situation, Extra),
    (   plan_route(Agent, Situation, Extra, PM, route(WPs0))
    ->  append(WPs0, [p(GX, GY)], WPs)
    ;   WPs = []
    ),
    (   WPs == [], memberchk(Mode, [go, subgoal])
    ->  NewMode = go
    ;   WPs \== [], memberchk(Mode, [go, subgoal])
    ->  NewMode = subgoal
    ;   NewMode = Mode
    ).
meta_rule(final_approach, Agent, _, Situation, Mode, decision(_, KB, _, _), approach,
          switch(KB, approach)) :-
    counter(Agent, verdict, approach),
    memberchk(Mode, [go, subgoal, detour(_, _)]),
    memberchk(robot(RX, RY), Situation),
    memberchk(goal(GX, GY), Situation),
    setting(Agent, world, world(_, _, _, _, _, _, _, _, NZ)),
    distance(RX, RY, GX, GY, DG),
    DG =< NZ.
meta_rule(surrounded, Agent, _, Situation, Mode, decision(_, KB, _, _), escape,
          switch(KB, EscapeKB)) :-
    memberchk(danger_quadrants(N), Situation),
    setting(Agent, surround_quadrants, K),
    N >= K,
    Mode \== escape, Mode \== approach,
    \+ ( Mode == subgoal, memberchk(closest(static), Situation) ),
    setting(Agent, escape_kb, EscapeKB), EscapeKB \== none.
meta_rule(evade, Agent, _, Situation, Mode, decision(stop, KB, _, _), escape,
          switch(KB, EscapeKB)) :-
    Mode \== escape,
    setting(Agent, escape_kb, EscapeKB), EscapeKB \== none,
    (   memberchk(closest(static), Situation)
    ->  Mode \== subgoal, Mode \== approach
    ;   memberchk(approaching(true), Situation),
        \+ shielded(Agent, Situation)
    ).
meta_rule(give_up_waiting, Agent, _, _, wait, decision(stop, KB, _, _), escape,
          switch(KB, EscapeKB)) :-
    setting(Agent, escape_kb, EscapeKB), EscapeKB \== none,
    setting(Agent, stop_patience, P),
    counter(Agent, stop_ticks, S),
    S >= P.
meta_rule(wait_for_mover, _, _, Situation, Mode, decision(stop, KB, _, _), wait, switch(KB, wait)) :-
    Mode \== wait, Mode \== escape,
    \+ ( memberchk(Mode, [subgoal, approach]), memberchk(closest(static), Situation) ).
meta_rule(cleared, Agent, _, _, wait, decision(A, KB, _, _), Mode, switch(wait, KB)) :-
    A \== stop,
    pursue_mode(Agent, Mode).
meta_rule(plan_ahead, Agent, _, Situation, go, _, subgoal, push_ahead(WPs)) :-
    counter(Agent, ahead, pending),
    set_counter(Agent, ahead, done),
    setting(Agent, plan, plan(_, PM, _, _)),
    plan_with_fallback(Agent, Situation, PM, route(WPs0)),
    memberchk(goal(GX, GY), Situation),
    append(WPs0, [p(GX, GY)], WPs).
meta_rule(oscillation, Agent, Percept, Situation, Mode, decision(_, KB, _, _), NewMode,
          escalate(Response)) :-
    setting(Agent, oscillation_window, W),
    counter(Agent, flat_ticks, F), F >= W,
    memberchk(Mode, [go, subgoal]),
    counter(Agent, flips, Flips), Flips >= 2,
    stall_response(Agent, Percept, Situation, KB, NewMode, Response).
meta_rule(stuck, Agent, Percept, Situation, Mode, decision(_, KB, _, _), NewMode,
          escalate(Response)) :-
    setting(Agent, oscillation_window, W),
    counter(Agent, flat_ticks, F), F >= 3 * W,
    memberchk(Mode, [go, subgoal, escape, wait, approach, detour(_, _)]),
    stall_response(Agent, Percept, Situation, KB, NewMode, Response).
meta_rule(slow_progress, Agent, Percept, Situation, Mode, decision(_, KB, _, _), NewMode,
          escalate(Response)) :-
    counter(Agent, slow, true),
    memberchk(Mode, [go, subgoal]),
    stall_response(Agent, Percept, Situation, KB, NewMode, Response).
meta_rule(detour_done, Agent, Percept, Situation, detour(Side, Left), decision(_, KB, _, _), Mode,
          detour_end(Side, KB)) :-
    (   path_clear(Percept, Situation)
    ->  true
    ;   Left =< 0,
        add_failed_side(Agent, Side)
    ),
    pursue_mode(Agent, Mode).

%   Quiet ticks
%
%   On most ticks no meta-rule fires: the robot pursues its goal (mode
%   go) or a subgoal (mode subgoal) with a KB move, and every meta-rule
%   above, tried in its turn, is refuted by its head or its first tests.
%   Trying them one by one, each clause with its lookups and its choice
%   point, cost a tenth of the tick.  A quiet tick is one where a few
%   tests made together refute at once the meta-rules quiet_refutes/2
%   names for its mode:
%
%     - the decision is a KB move, neither success nor stop
%       (goal_reached, false_claim, evade, wait_for_mover);
%     - the mode is go with the goal heading the agenda, or subgoal
%       (escape_done, give_up_waiting, cleared, detour_done; in go,
%       subgoal_reached and subgoal_blocked, which need a subgoal at the
%       head; in subgoal, plan_ahead, which needs go);
%     - the goal's verdict is clear (unreachable_goal, final_approach);
%     - stale < give_up_ticks (give_up);
%     - 0 =< flat_ticks < oscillation_window (oscillation, and stuck at
%       three windows);
%     - slow is not set (slow_progress), ahead is not pending
%       (plan_ahead);
%     - fewer danger quadrants than surround_quadrants, or none sensed
%       (surrounded).
%
%   any_meta_rule/8 then tries only the other meta-rules, in their order
%   (quiet_candidates/2): none on a quiet tick in go, subgoal_reached and
%   subgoal_blocked in subgoal.  The decisions are those of trying every
%   meta-rule, because each one refuted fails there without an effect
%   or an error: plunit checks it for each, on random ticks placed at
%   the bounds of these tests.  (The tests are made once, before the
%   candidates are tried; what a candidate changes, a plan kept in the
%   store, is nothing they read.)  Who changes a meta-rule's first tests
%   changes its refutation here too; a meta-rule added above and not
%   named in quiet_refutes/2 is tried on every tick, quiet or not.  A
%   tick that is not quiet (a value not an integer included) tries them
%   all, as before.

quiet_tick(go, Agent, Situation, decision(Action, _, _, _), Names) :-
    nonvar(Agent), Agent = '$mission'(_, C, S, state(_, [goal(_, _)|_], _)),
    quiet_counters(Action, C, S, Situation),
    quiet_candidates(go, Names).
quiet_tick(subgoal, Agent, Situation, decision(Action, _, _, _), Names) :-
    nonvar(Agent), Agent = '$mission'(_, C, S, _),
    quiet_counters(Action, C, S, Situation),
    quiet_candidates(subgoal, Names).

quiet_counters(Action, C, S, Situation) :-
    Action \== success, Action \== stop,
    counter_values_in(C, [verdict-Verdict, stale-Stale, flat_ticks-Flat, slow-Slow, ahead-Ahead]),
    Verdict == clear,
    setting_values_in(S, [give_up_ticks-GiveUp, oscillation_window-Window, surround_quadrants-K]),
    integer(Stale), integer(GiveUp), Stale < GiveUp,
    integer(Flat), integer(Window), Flat >= 0, Flat < Window,
    Slow \== true, Ahead \== pending,
    (   memberchk(danger_quadrants(N), Situation)
    ->  integer(N), integer(K), N < K
    ;   true
    ).

%   quiet_refutes(?Mode, ?Names): the meta-rules a quiet tick in Mode
%   refutes (the tests above).

quiet_refutes(go, [goal_reached, false_claim, unreachable_goal, give_up, escape_done,
                   subgoal_reached, subgoal_blocked, final_approach, surrounded, evade,
                   give_up_waiting, wait_for_mover, cleared, plan_ahead, oscillation, stuck,
                   slow_progress, detour_done]).
quiet_refutes(subgoal, [goal_reached, false_claim, unreachable_goal, give_up, escape_done,
                        final_approach, surrounded, evade, give_up_waiting, wait_for_mover,
                        cleared, plan_ahead, oscillation, stuck, slow_progress, detour_done]).

%   quiet_candidates(?Mode, ?Names): the meta-rules a quiet tick in Mode
%   tries, in their order: every meta-rule quiet_refutes/2 does not name.
%   Made when this file is compiled, from the clauses of meta_rule/8
%   above; a name in quiet_refutes/2 that is no meta-rule is an error
%   then.

term_expansion(quiet_candidates_table, Clauses) :-
    findall(Name, clause(meta_rule(Name, _, _, _, _, _, _, _), _), Names0),
    list_to_set(Names0, Names),
    findall(quiet_candidates(Mode, Candidates),
            ( quiet_refutes(Mode, Refuted),
              (   member(R, Refuted), \+ memberchk(R, Names)
              ->  domain_error(meta_rule_name, R)
              ;   true
              ),
              exclude(refuted_by(Refuted), Names, Candidates) ),
            Clauses).

refuted_by(Refuted, Name) :-
    memberchk(Name, Refuted).

quiet_candidates_table.

%   movers_leave_way(+Agent, +Situation, +RX, +RY, +NX, +NY)
%
%   The sensed movers leave the way from the robot to the point (NX, NY)
%   free: the compass move towards it keeps at least the collision
%   band's surface gap (rad_col less the trained obstacle radius and the
%   robot's, 0.07 m) from every sensed obstacle over the shield's
%   horizon.  Movers are the shield's business; a route is not kept
%   round where a mover was.

movers_leave_way(Agent, Situation, RX, RY, NX, NY) :-
    setting(Agent, world, world(_, _, R, OR, _, _, _, Col, _)),
    DX is NX - RX, DY is NY - RY,
    compass(DX, DY, D),
    (   memberchk(obstacles(Os), Situation), Os \== []
    ->  shield_move(Agent, Situation, D, _, G),
        G >= Col - OR - R
    ;   true
    ).

%   shielded(+Agent, +Situation): the shield watches the moving obstacles
%   (the geometry is known and the sensed obstacles are given).

shielded(Agent, Situation) :-
    \+ setting(Agent, world, none),
    memberchk(obstacles(_), Situation).

%   pursue_mode(+Agent, -Mode): subgoal while a subgoal heads the agenda, else go.

pursue_mode(Agent, Mode) :-
    (   agenda_of(Agent, [subgoal(_, _)|_])
    ->  Mode = subgoal
    ;   Mode = go
    ).

%   stall_response(+Agent, +Percept, +Situation, +KB, -Mode, -Response)
%
%   The escalating answer to a stall (oscillation or stuck), by the
%   number of stalls already answered for this goal (level): the first
%   is a detour round the closest obstacle; the next ones a plan round
%   the static and the sensed moving obstacles, whose waypoints become
%   subgoals (when the way is straight, the goal's own position is the
%   one subgoal: the robot then heads for it with the subgoal rules,
%   which keep a KB move only within 45 degrees of it); when no route
%   exists the goal is unreachable; after plan_budget plans, a stall
%   gives up if the robot has not got closer to the goal for a third of
%   give_up_ticks, else it is answered by a detour again.  Without the geometry (no world option) every stall
%   is answered by a detour, as before.

stall_response(Agent, Percept, Situation, KB, Mode, Response) :-
    counter(Agent, level, Level),
    (   Level =:= 0, setting(Agent, first_response, detour)
    ;   setting(Agent, world, none)
    ;   \+ memberchk(robot(_, _), Situation)
    ),
    !,
    setting(Agent, detour_ticks, Ticks),
    memberchk(obstacle(direction, OD), Situation),
    memberchk(target(direction, GD), Percept),
    detour_side(Agent, OD, GD, Side),
    Mode = detour(Side, Ticks),
    Response = detour(KB, Side).
stall_response(Agent, Percept, Situation, KB, Mode, Response) :-
    setting(Agent, plan, plan(_, _, _, Budget)),
    counter(Agent, plans, P), P >= Budget,
    !,
    setting(Agent, give_up_ticks, G),
    counter(Agent, stale, S),
    (   S * 3 >= G
    ->  format(atom(Reason), 'still stalled after ~w plans, ~w ticks without a step closer to the goal',
               [P, S]),
        Mode = gave_up, Response = outcome(gave_up, Reason)
    ;   setting(Agent, detour_ticks, Ticks),
        memberchk(obstacle(direction, OD), Situation),
        memberchk(target(direction, GD), Percept),
        detour_side(Agent, OD, GD, Side),
        Mode = detour(Side, Ticks),
        Response = detour(KB, Side)
    ).
stall_response(Agent, _, Situation, _, Mode, Response) :-
    setting(Agent, plan, plan(_, PM, _, _)),
    (   counter(Agent, plans, 0),
        straight_way_clear(Agent, Situation)
    ->  Result = route([])
    ;   plan_with_fallback(Agent, Situation, PM, Result)
    ),
    (   Result = route(WPs0)
    ->  memberchk(goal(GX, GY), Situation),       % the route ends on the goal itself, as a subgoal
        append(WPs0, [p(GX, GY)], WPs),
        Mode = subgoal, Response = push(WPs)
    ;   Result = no_route(Reason),
        Mode = unreachable, Response = outcome(unreachable, Reason)
    ).

%   straight_way_clear(+Agent, +Situation): the straight way from the
%   robot to the goal keeps out of every static obstacle's collision
%   band, and out of the not-safe zone of those that do not hold the
%   robot already: only movers stand in it, and they move on.

straight_way_clear(Agent, Situation) :-
    setting(Agent, world, world(_, _, _, OR, _, _, _, Col, NZ)),
    setting(Agent, statics, Os),
    memberchk(robot(RX, RY), Situation),
    memberchk(goal(GX, GY), Situation),
    Band is Col - OR,
    line_clear(RX, RY, GX, GY, Os, Band),
    Zone is NZ - OR,
    exclude(holds_robot(RX, RY, Zone), Os, Far),
    line_clear(RX, RY, GX, GY, Far, Zone).

%   plan_with_fallback(+Agent, +Situation, +Margin, -Result)
%
%   A route round the static obstacles and the sensed movers keeping
%   Margin of surface gap, else half of it; else round the static
%   obstacles alone with Margin, half of it, or contact only: a narrow
%   passage is taken rather than none.  Only the last can say that no
%   route exists: movers move, so they never make a goal unreachable.

plan_with_fallback(Agent, Situation, PM, Result) :-
    PM2 is PM / 2,
    movers_as_obstacles(Situation, Movers),
    (   Movers == []
    ->  Tries = [[]-PM, []-PM2, []-0.0]
    ;   Tries = [Movers-PM, Movers-PM2, []-PM, []-PM2, []-0.0]
    ),
    plan_tries(Tries, Agent, Situation, Result).

plan_tries([Extra-M|Tries], Agent, Situation, Result) :-
    plan_route(Agent, Situation, Extra, M, R0),
    (   R0 = route(_)
    ->  Result = R0
    ;   Tries == []
    ->  Result = R0
    ;   plan_tries(Tries, Agent, Situation, Result)
    ).

%   movers_as_obstacles(+Situation, -Obstacles)
%
%   The sensed moving obstacles, for the planner, as static ones where
%   they are, each grown by the distance it covers in half a second.

movers_as_obstacles(Situation, Extra) :-
    (   memberchk(obstacles(Sensed), Situation)
    ->  findall(o(X, Y, R1),
                ( member(o(X, Y, R, VX, VY), Sensed),
                  \+ (VX =:= 0, VY =:= 0),
                  R1 is R + 0.5 * sqrt(VX * VX + VY * VY)
                ),
                Extra)
    ;   Extra = []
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
    (   failed_side(Agent, Preferred)
    ->  other_side(Preferred, Side)
    ;   Side = Preferred
    ).

compass_gap(A, B, Gap) :-
    compass_index(A, I),
    compass_index(B, J),
    D is abs(I - J) mod 8,
    Gap is min(D, 8 - D).

compass_index(north, 0).
compass_index(northeast, 1).
compass_index(east, 2).
compass_index(southeast, 3).
compass_index(south, 4).
compass_index(southwest, 5).
compass_index(west, 6).
compass_index(northwest, 7).

other_side(left, right).
other_side(right, left).

%   apply_effect(+Effect, +Agent, -What, -Advance)

apply_effect(advance(KB), Agent, What, true) :-
    agenda_of(Agent, Goals),
    strip_subgoals(Goals, [goal(Name, _)|Rest]),
    set_agenda(Agent, Rest),
    counter(Agent, goal_index, I0),
    I1 is I0 + 1,
    set_counter(Agent, goal_index, I1),
    reset_counters(Agent),
    (   Rest = [goal(Next, NextKB)|_]
    ->  format(atom(What), 'reached ~w with ~w; next goal ~w with ~w', [Name, KB, Next, NextKB])
    ;   format(atom(What), 'reached ~w with ~w; mission complete', [Name, KB])
    ).
apply_effect(false_claim(KB, Rule, Zone), _Agent, What, false) :-
    format(atom(What), '~w/~w concluded success in the ~w zone: not the goal (the world decides)',
           [KB, Rule, Zone]).
apply_effect(switch(From, To), _Agent, What, false) :-
    format(atom(What), '~w -> ~w', [From, To]).
apply_effect(detour_end(Side, KB), Agent, What, false) :-
    restart_watch(Agent),
    format(atom(What), '~w -> ~w', [detour(Side), KB]).
apply_effect(outcome(_, Reason), _Agent, Reason, false).
apply_effect(hold(What), _Agent, What, false).
apply_effect(escalate(Response), Agent, What, false) :-
    bump(Agent, level),
    restart_watch(Agent),
    respond(Response, Agent, What).
apply_effect(push_ahead(WPs), Agent, What, false) :-
    respond(push(WPs), Agent, What).
apply_effect(pop_subgoal, Agent, What, false) :-
    agenda_of(Agent, [subgoal(X, Y)|Rest]),
    set_agenda(Agent, Rest),
    restart_watch(Agent),
    clear_counter(Agent, best_wp),
    format(atom(What), 'subgoal (~2f, ~2f) reached', [X, Y]).
apply_effect(replace(WPs), Agent, What, false) :-
    set_route(Agent, WPs),
    length(WPs, N),
    format(atom(What), 'subgoal blocked: re-planned, ~w waypoints ~w', [N, WPs]).

respond(detour(KB, Side), _Agent, What) :-
    format(atom(What), '~w -> ~w', [KB, detour(Side)]).
respond(push(WPs), Agent, What) :-
    bump(Agent, plans),
    set_route(Agent, WPs),
    length(WPs, N),
    format(atom(What), 'planned a route: ~w waypoints ~w', [N, WPs]).
respond(outcome(_, Reason), _Agent, Reason).

%   set_route(+Agent, +Waypoints)
%
%   The agenda's subgoals become Waypoints (then the goals), and the
%   watch of progress towards a waypoint starts afresh.

set_route(Agent, WPs) :-
    agenda_of(Agent, Goals),
    strip_subgoals(Goals, Rest),
    subgoals(WPs, Rest, Agenda),
    set_agenda(Agent, Agenda),
    clear_counter(Agent, best_wp).

subgoals(WPs, Rest, Agenda) :-
    reverse(WPs, Rev),
    foldl(push_subgoal, Rev, Rest, Agenda).

push_subgoal(p(X, Y), A0, [subgoal(X, Y)|A0]).

restart_watch(Agent) :-
    set_counter(Agent, flat_ticks, 0),
    set_counter(Agent, flips, 0),
    clear_counter(Agent, slow),
    clear_counter(Agent, window).

%   way_blocked(+Agent, +Situation): the straight way from the robot to
%   the goal passes through a static obstacle's collision band, or
%   through the not-safe zone of one the robot is not already in (the
%   KB's not-safe rules deal with that one).

way_blocked(Agent, Situation) :-
    setting(Agent, world, _),
    setting(Agent, statics, _),
    memberchk(robot(_, _), Situation),
    memberchk(goal(_, _), Situation),
    \+ straight_way_clear(Agent, Situation).

holds_robot(RX, RY, Zone, o(X, Y, R)) :-
    distance(RX, RY, X, Y, D),
    D =< R + Zone.

%   watch_efficiency(+Agent, +Situation)
%
%   With the geometry: every oscillation_window ticks, compare how much
%   closer to its target (the subgoal heading the agenda, else the goal)
%   the robot got (its least distance so far) with
%   the way it could have made (one move a tick); below the
%   progress_efficiency fraction, set the slow flag for the
%   slow_progress meta-rule.  The window is one fact, window(N, Best0, Best).

watch_efficiency(Agent, Situation) :-
    mission_terms(Agent, C, S),          % the store, looked up once for the watch
    setting_in(S, efficiency, E), E > 0,
    setting_in(S, world, world(_, _, _, _, Step, _, _, _, _)),
    memberchk(robot(RX, RY), Situation),
    memberchk(goal(GX0, GY0), Situation),
    !,
    (   agenda_of(Agent, [subgoal(GX, GY)|_])
    ->  true
    ;   GX = GX0, GY = GY0
    ),
    distance(RX, RY, GX, GY, D),
    (   counter_in(C, window, window(N0, B0, Best0))
    ->  true
    ;   N0 = 0, B0 = D, Best0 = D
    ),
    Best is min(Best0, D),
    N is N0 + 1,
    setting_in(S, oscillation_window, W),
    (   N >= W
    ->  (   B0 - Best < E * W * Step
        ->  set_counter_in(C, slow, true)
        ;   set_counter_in(C, slow, '$unset')     % clear_counter/2
        ),
        set_counter_in(C, window, window(0, Best, Best))
    ;   N0 > 0,                                   % the window's term, changed in place
        counter_in(C, window, Window)
    ->  nb_setarg(1, Window, N),
        (   Best == Best0
        ->  true
        ;   nb_setarg(3, Window, Best)
        )
    ;   set_counter_in(C, window, window(N, B0, Best))
    ).
watch_efficiency(_, _).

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


                 /*******************************
                 *           GEOMETRY           *
                 *******************************/

%   The geometry below works on the situation's robot(X, Y), goal(X, Y)
%   and obstacles(Os) (sensed: o(X, Y, R, VX, VY)) and the mission's
%   static obstacles (o(X, Y, R)), in metres, with the field's origin at
%   its south-west corner.

%   distance/5 is defined at the top of the file, to be compiled inline
%   everywhere (inline_goal/1).

%   region(+DX, +DY, -Quadrant): the quadrant r1..r4 of a vector, as
%   qlkb.learning.abstraction.region (half-open by angle).

region(DX, DY, r1) :- DX > 0, DY >= 0, !.
region(DX, DY, r2) :- DX =< 0, DY > 0, !.
region(DX, DY, r3) :- DX < 0, DY =< 0, !.
region(DX, DY, r4) :- DX >= 0, DY < 0, !.
region(_, _, r1).

%   sector8(+DX, +DY, -Sector): the sector s1..s8 of a vector, as
%   qlkb.learning.abstraction.sector8: half-open sectors of 45 degrees
%   counter-clockwise from east, s1 = [0, 45), s2 = [45, 90) ...; two
%   sectors make up each quadrant of region/3, decided by comparing |DX|
%   with |DY| (no trigonometry); the zero vector is in s1.

sector8(DX, DY, S) :-
    region(DX, DY, Q),
    AX is abs(DX), AY is abs(DY),
    sector_of(Q, AX, AY, S).

sector_of(r1, AX, AY, S) :- ( AY < AX ; AX =:= 0, AY =:= 0 ), !, S = s1.
sector_of(r1, _, _, s2).
sector_of(r2, AX, AY, S) :- ( AX < AY -> S = s3 ; S = s4 ).
sector_of(r3, AX, AY, S) :- ( AY < AX -> S = s5 ; S = s6 ).
sector_of(r4, AX, AY, S) :- ( AX < AY -> S = s7 ; S = s8 ).

%   compass(+DX, +DY, -Direction): the compass move closest in angle to
%   a vector, as qlkb.learning.abstraction.compass.

compass(DX, DY, D) :-
    AX is abs(DX), AY is abs(DY),
    T = 0.41421356237309503,                    % tan(22.5 degrees)
    (   AX =:= 0, AY =:= 0
    ->  D = east
    ;   AY < T * AX
    ->  ( DX > 0 -> D = east ; D = west )
    ;   AX < T * AY
    ->  ( DY > 0 -> D = north ; D = south )
    ;   DX > 0
    ->  ( DY > 0 -> D = northeast ; D = southeast )
    ;   DY > 0
    ->  D = northwest
    ;   D = southwest
    ).

%   move_vector(?Move, -UX, -UY): the unit vector of a compass move (0 for stop).

move_vector(north, 0.0, 1.0).
move_vector(northeast, 0.7071067811865476, 0.7071067811865476).
move_vector(east, 1.0, 0.0).
move_vector(southeast, 0.7071067811865476, -0.7071067811865476).
move_vector(south, 0.0, -1.0).
move_vector(southwest, -0.7071067811865476, -0.7071067811865476).
move_vector(west, -1.0, 0.0).
move_vector(northwest, -0.7071067811865476, 0.7071067811865476).
move_vector(stop, 0.0, 0.0).

target_point(subgoal(X, Y), _, X, Y).
target_point(goal(_, _), Situation, X, Y) :-
    memberchk(goal(X, Y), Situation).

plan_obstacles(Agent, _Situation, Os) :-
    setting(Agent, statics, Os).

%   near_line(+AX, +AY, +DX, +DY, +L2, +X, +Y, +M): the point (X, Y) is
%   within M of the line through (AX, AY) along (DX, DY), L2 the
%   vector's squared length (the cross product's square against
%   M * M * L2; any point when L2 is 0).  The segment lies on the line,
%   so a point farther than M from the line is farther than M from the
%   segment: with M a micrometre more than the band, such an obstacle
%   passes segment_gap2/8's exact test for certain (in a field of some
%   metres the floats' errors in either are below 1.0e-13 m), and that
%   test, three times the work, is not made.  The decision is the exact
%   test's either way.

near_line(AX, AY, DX, DY, L2, X, Y, M) :-
    C is DX * (Y - AY) - DY * (X - AX),
    C * C =< M * M * L2.

inline_goal(near_line(_, _, _, _, _, _, _, _)).

%   line_clear(+AX, +AY, +BX, +BY, +Obstacles, +Clear)
%
%   The segment from A to B keeps at least Clear (m) from the surface of
%   every o(X, Y, R) of Obstacles (Clear is the robot's radius plus a margin).

line_clear(AX, AY, BX, BY, Os, Clear) :-
    DX is BX - AX, DY is BY - AY,
    L2 is DX * DX + DY * DY,
    obstacles_clear(Os, AX, AY, DX, DY, L2, Clear).

%   obstacles_clear(+Os, +AX, +AY, +DX, +DY, +L2, +Clear): no o(X, Y, R)
%   of Os (other terms are skipped) comes closer than R + Clear to the
%   segment: a deterministic loop, not the negation of member/2 and the
%   test, which leaves and retries a choice point for each obstacle.

obstacles_clear([], _, _, _, _, _, _).
obstacles_clear([O|Os], AX, AY, DX, DY, L2, Clear) :-
    (   O = o(X, Y, R),
        near_line(AX, AY, DX, DY, L2, X, Y, R + Clear + 1.0e-6),
        segment_gap2(AX, AY, DX, DY, L2, X, Y, D2),
        D2 < (R + Clear) * (R + Clear)
    ->  fail
    ;   obstacles_clear(Os, AX, AY, DX, DY, L2, Clear)
    ).

segment_gap2(AX, AY, DX, DY, L2, X, Y, D2) :-
    (   L2 =:= 0
    ->  T = 0.0
    ;   T0 is ((X - AX) * DX + (Y - AY) * DY) / L2,
        T is max(0.0, min(1.0, T0))
    ),
    PX is AX + T * DX - X,
    PY is AY + T * DY - Y,
    D2 is PX * PX + PY * PY.


                 /*******************************
                 *        GOAL VERDICT          *
                 *******************************/

%   goal_verdict(+Agent, +Situation, -Verdict)
%
%   Made once, on the first tick of a goal (with the world option):
%
%     - unreachable(Reason) if every point of the goal's victory zone
%       (rad_vz round it) inside the field lies in the collision band of
%       a static obstacle (rad_col from an obstacle of the trained
%       radius, at the same surface gap): the robot would have to enter
%       the band, which the project's safety margins forbid; or if the
%       straight way is blocked and no route exists even with contact as
%       the only limit (plan_route/5 with margin 0);
%     - approach if the goal itself lies in such a band (part of its
%       victory zone does not): near it the final approach takes over
%       from the KB, whose collision rule would only say stop;
%     - clear otherwise.

goal_verdict(Agent, Situation, V) :-
    setting(Agent, world, world(L, W, R, OR, _, _, VZ, Col, _)),
    memberchk(goal(GX, GY), Situation),
    memberchk(robot(RX, RY), Situation),
    setting(Agent, statics, Os),
    (   \+ victory_point(GX, GY, VZ, L, W, R, OR, Col, Os)
    ->  format(atom(Reason),
               'unreachable: the goal''s victory zone (~2f m round (~2f, ~2f)) lies within the collision band (~2f m) of the obstacles',
               [VZ, GX, GY, Col]),
        V = unreachable(Reason)
    ;   \+ line_clear(RX, RY, GX, GY, Os, R),
        no_route_with_contact(Agent, Situation, Why)
    ->  atom_concat('unreachable: ', Why, Reason),
        V = unreachable(Reason)
    ;   in_band(GX, GY, OR, Col, Os)
    ->  V = approach
    ;   V = clear
    ).

%   no_route_with_contact(+Agent, +Situation, -Why): no route to the goal
%   exists even with contact as the only limit (plan_route/5 with no
%   extra obstacle and margin 0), Why saying what stops it.  With
%   plan_ahead on, the straight way blocked here means the plan_ahead
%   meta-rule will ask for a route with the plan's margin and the
%   sensed movers (plan_with_fallback/4's first try), most often this
%   very tick: that route is planned first (plan_route/5 keeps it for
%   the meta-rule).  If it starts from the robot's own cell and ends in
%   the goal's, a route with contact exists too (every cell free with
%   the margin and the movers is free with neither, so the same cells
%   connect the same two cells), and the plan with contact is not made;
%   else it is.  The verdict is the same either way.

no_route_with_contact(Agent, Situation, Why) :-
    (   setting(Agent, plan_ahead, true),
        setting(Agent, plan, plan(_, PM, _, _)),
        movers_as_obstacles(Situation, Movers),
        plan_route_own(Agent, Situation, Movers, PM, route(_), true)
    ->  fail
    ;   plan_route(Agent, Situation, [], 0.0, no_route(Why))
    ).

%   victory_point(+GX, +GY, +VZ, +L, +W, +R, +OR, +Col, +Obstacles): the
%   goal, or one of 32 points at 0.5 and 0.95 VZ round it, is a place for
%   the robot inside the field and outside every obstacle's collision band.

victory_point(GX, GY, VZ, L, W, R, OR, Col, Os) :-
    between(0, 32, K),
    (   K =:= 0
    ->  PX = GX, PY = GY
    ;   A is (K mod 16) * pi / 8,
        ( K =< 16 -> F = 0.95 ; F = 0.5 ),
        PX is GX + F * VZ * cos(A),
        PY is GY + F * VZ * sin(A)
    ),
    PX >= R, PX =< L - R, PY >= R, PY =< W - R,
    \+ in_band(PX, PY, OR, Col, Os),
    !.

in_band(X, Y, OR, Col, Os) :-
    member(o(OX, OY, Ro), Os),
    distance(X, Y, OX, OY, D),
    D - Ro + OR =< Col,
    !.


                 /*******************************
                 *           SHIELD             *
                 *******************************/

%   shield(+Agent, +Situation, +Decision0, -Decision, +Fired0, -Fired)
%
%   The safety shield (shielded RL, Alshiekh et al. 2018): before the
%   move of Decision0 is executed, predict the sensed obstacles at their
%   current velocity (no bounces) and the robot on that move, and veto
%   the move if some obstacle's surface comes within shield_margin of
%   the robot's: for a moving obstacle at any time from one tick to
%   shield_horizon seconds ahead, for a static one after this tick.  A
%   vetoed move is replaced by the safe move (stop included) closest in
%   direction to it, the one with the larger predicted gap on a tie (or,
%   when the KB said stop, the safe move with the largest gap); when no
%   move is safe, by the move with the largest predicted gap.  The KB
%   and CF of the decision are kept, the rule becomes `shield`, and each
%   veto is logged.

shield(Agent, Situation, decision(A, KB, Rule, CF), Decision, Fired0, Fired) :-
    memberchk(obstacles(Os), Situation),
    Os \== [],
    move_vector(A, _, _),                       % a compass move or stop
    shield_context(Agent, Situation, Os, Ctx),
    shield_gap(Ctx, A, Safe, _),
    !,
    (   Safe == true
    ->  Decision = decision(A, KB, Rule, CF), Fired = Fired0
    ;   Ctx = shield_context(_, _, _, _, _, _, _, _, H, M),
        shield_levels(A, Levels),
        shield_pick(Levels, Ctx, M, none, Best, BestGap),
        (   BestGap >= M
        ->  Note = ''
        ;   Note = ' (no safe move: the largest gap)'
        ),
        format(atom(What), 'vetoed ~w: an obstacle within ~2f m in ~2f s; ~w instead, gap ~3f m~w',
               [A, M, H, Best, BestGap, Note]),
        Decision = decision(Best, KB, shield, CF),
        Fired = [event(shield, What)|Fired0]
    ).
shield(_, _, Decision, Decision, Fired, Fired).

%   shield_pick(+Levels, +Context, +Margin, +Fallback0, -Move, -Gap): the
%   shield's replacement for a vetoed move A, Levels its candidates
%   (shield_levels/2): the moves 1 compass step off A, then 2 (stop
%   among them), 3 and 4, each level in moves/1's order (for A = stop,
%   one level of the eight compass moves).  The first level with a safe
%   move (Gap >= Margin) gives the safe one with the largest gap, the
%   first in that order of those with the same; if no move of any level
%   is safe, the move with the largest gap of all, the first in moves/1's
%   order of those with the same (Fallback, f(Gap, Index, Move), kept
%   over the levels looked at).  The gaps of a level are computed only
%   if no level before has a safe move: the first of every candidate
%   keyed k(Safe ? 0 : 1, Steps off A (0 for A = stop or an unsafe
%   move), -Gap) and keysorted (stable), without the gaps of the levels
%   after it.  (For A = stop the two agree as well: the move with the
%   largest gap is safe if any is.)

shield_pick([], _, _, f(Gap, _, Move), Move, Gap).
shield_pick([Level|Levels], Ctx, M, F0, Move, Gap) :-
    level_gaps(Level, Ctx, M, none, Safe, F0, F1),
    (   Safe = b(G, Mv)
    ->  Move = Mv, Gap = G
    ;   shield_pick(Levels, Ctx, M, F1, Move, Gap)
    ).

level_gaps([], _, _, Safe, Safe, F, F).
level_gaps([I-Mv|Mvs], Ctx, M, Safe0, Safe, F0, F) :-
    shield_gap(Ctx, Mv, _, G),
    (   G >= M,
        (   Safe0 = b(G0, _)
        ->  G > G0
        ;   true
        )
    ->  Safe1 = b(G, Mv)
    ;   Safe1 = Safe0
    ),
    (   F0 = f(FG, FI, _),
        (   G < FG
        ->  true
        ;   G =:= FG, I > FI
        )
    ->  F1 = F0
    ;   F1 = f(G, I, Mv)
    ),
    level_gaps(Mvs, Ctx, M, Safe1, Safe, F1, F).

%   compass_turn(?A, ?B, ?Gap): compass_gap/3 as the table of its 64
%   answers, made when this file is compiled: the move checks' and a
%   subgoal's move's turn tests are one indexed lookup instead of
%   compass_gap/3's three calls and its arithmetic (it fails alike for
%   anything but two compass moves).

term_expansion(compass_turn_table, Table) :-
    findall(compass_turn(A, B, Gap),
            ( compass_index(A, _), compass_index(B, _), compass_gap(A, B, Gap) ),
            Table).

compass_turn_table.

%   moves(-Moves): the compass moves and stop, in move_vector/3's order:
%   the candidates the move checks walk (the shield's, the re-aim's, the
%   final step's).

moves([north, northeast, east, southeast, south, southwest, west, northwest, stop]).

%   reaim_levels(?D0, ?Levels): the re-aim's candidates for the goal's
%   direction D0 (reaim_pick/4), level by level: the compass moves 0, then
%   1 compass step off D0, then stop, then the moves 2 steps off, each
%   level in moves/1's order; a table made when this file is compiled.

term_expansion(reaim_levels_table, Table) :-
    moves(Moves),
    findall(reaim_levels(D0, [L0, L1, [stop], L2]),
            ( compass_index(D0, _),
              findall(Mv, ( member(Mv, Moves), Mv \== stop, compass_gap(Mv, D0, 0) ), L0),
              findall(Mv, ( member(Mv, Moves), Mv \== stop, compass_gap(Mv, D0, 1) ), L1),
              findall(Mv, ( member(Mv, Moves), Mv \== stop, compass_gap(Mv, D0, 2) ), L2) ),
            Table).

reaim_levels_table.

%   shield_levels(?A, ?Levels): the shield's candidates in place of a
%   vetoed A (shield_pick/6), as I-Move, I the move's place in moves/1:
%   for a compass move A, the moves 1, 2 (and stop), 3 and 4 compass
%   steps off it, each level in moves/1's order; for stop, the eight
%   compass moves.  A table made when this file is compiled.

term_expansion(shield_levels_table, Table) :-
    moves(Moves),
    findall(I-Mv, nth1(I, Moves, Mv), Indexed),
    findall(shield_levels(A, Levels),
            (   compass_index(A, _),
                findall(Level,
                        ( between(1, 4, D),
                          findall(I-Mv,
                                  ( member(I-Mv, Indexed),
                                    (   Mv == stop
                                    ->  D =:= 2
                                    ;   compass_gap(A, Mv, D)
                                    ) ),
                                  Level) ),
                        Levels)
            ;   A = stop,
                findall(I-Mv, ( member(I-Mv, Indexed), Mv \== stop ), All),
                Levels = [All]
            ),
            Table).

shield_levels_table.

%!  shield_move(+Agent, +Situation, +Move, -Safe, -Gap) is semidet.
%
%   Gap is the least predicted surface gap between the robot making Move
%   (a compass move or stop) and the sensed obstacles of Situation (see
%   shield/6); Safe is `true` if Gap >= shield_margin, else `false`.
%   Fails without the world option or robot(X, Y) and obstacles(Os).
%   A move into a wall the robot touches keeps only its component along
%   the wall, as the reactive level clips it.

shield_move(Agent, Situation, Move, Safe, Gap) :-
    memberchk(obstacles(Os), Situation),
    shield_context(Agent, Situation, Os, Ctx),
    shield_gap(Ctx, Move, Safe, Gap).

%   shield_context(+Agent, +Situation, +Os, -Context) is semidet: what
%   shield_gap/4 needs of the mission's settings and of the situation
%   (the robot, and Os, its sensed obstacles), read once for all the
%   moves a predicate checks: each lookup in the situation is a scan of
%   its list.  Fails without the world option or robot(X, Y).

shield_context(Agent, Situation, Os, Context) :-
    setting(Agent, world, World),
    memberchk(robot(RX, RY), Situation),
    shield_context(Agent, World, RX, RY, Os, Context).

%   shield_context(+Agent, +World, +RX, +RY, +Os, -Context): the same
%   for a predicate that has read the world setting and the robot.

shield_context(Agent, world(L, W, R, _, Step, DT, _, _, _), RX, RY, Os,
               shield_context(RX, RY, Os, L, W, R, V, DT, H, M)) :-
    setting(Agent, shield, shield(H, M)),
    V is Step / DT.

%   shield_gap(+Context, +Move, -Safe, -Gap) is semidet: shield_move/5
%   on a context of shield_context/4 (fails for a Move that is not a
%   compass move or stop).

shield_gap(Context, Move, Safe, Gap) :-
    move_vector(Move, UX0, UY0),
    clip_move(Context, UX0, UY0, UX, UY),
    vector_gap(Context, UX, UY, Safe, Gap).

%   clip_move(+Context, +UX0, +UY0, -UX, -UY): what the walls the robot
%   touches leave of the unit vector (UX0, UY0) (wall_clip/5 on each
%   axis): (UX, UY) is (UX0, UY0) itself unless the move heads into one.

clip_move(shield_context(RX, RY, _, L, W, R, _, _, _, _), UX0, UY0, UX, UY) :-
    wall_clip(UX0, RX, R, L, UX),
    wall_clip(UY0, RY, R, W, UY).

%   vector_gap(+Context, +UX, +UY, -Safe, -Gap): shield_gap/4 for the
%   robot moving along the clipped unit vector (UX, UY).

vector_gap(shield_context(RX, RY, Os, _, _, R, V, DT, H, M), UX, UY, Safe, Gap) :-
    VRX is UX * V, VRY is UY * V,
    obstacles_gap(Os, RX, RY, VRX, VRY, R, DT, H, 1.0e9, Gap),
    ( Gap >= M -> Safe = true ; Safe = false ).

wall_clip(U0, P, R, Size, U) :-
    (   U0 < 0, P =< R + 1.0e-6
    ->  U = 0.0
    ;   U0 > 0, P >= Size - R - 1.0e-6
    ->  U = 0.0
    ;   U = U0
    ).

obstacle_gap(RX, RY, VRX, VRY, R, DT, H, o(X, Y, Ro, VX, VY), G0, G) :-
    PX is X - RX, PY is Y - RY,
    WX is VX - VRX, WY is VY - VRY,
    (   VX =:= 0, VY =:= 0
    ->  T = DT
    ;   W2 is WX * WX + WY * WY,
        (   W2 =:= 0
        ->  T = DT
        ;   T0 is -(PX * WX + PY * WY) / W2,
            T is max(DT, min(H, T0))
        )
    ),
    DX is PX + WX * T, DY is PY + WY * T,
    G1 is sqrt(DX * DX + DY * DY) - Ro - R,
    G is min(G0, G1).

%   obstacles_gap(+Os, +RX, +RY, +VRX, +VRY, +R, +DT, +H, +G0, -G): the
%   fold of obstacle_gap/10 over Os, from G0, written out with the one
%   clause compiled inline (inline_goal/1): no closure
%   called for each sensed obstacle of each move the shield checks.

inline_goal(obstacle_gap(_, _, _, _, _, _, _, _, _, _)).

obstacles_gap([], _, _, _, _, _, _, _, G, G).
obstacles_gap([O|Os], RX, RY, VRX, VRY, R, DT, H, G0, G) :-
    obstacle_gap(RX, RY, VRX, VRY, R, DT, H, O, G0, G1),
    obstacles_gap(Os, RX, RY, VRX, VRY, R, DT, H, G1, G).


                 /*******************************
                 *           PLANNER            *
                 *******************************/

%!  plan_route(+Agent, +Situation, +Extra, +Margin, -Result) is semidet.
%
%   A* on a grid of plan_resolution cells over the field, 8-connected
%   (no corner cutting), round the mission's static obstacles and the
%   Extra ones (o(X, Y, R)): a cell is free when its centre keeps Margin
%   of surface gap from every obstacle and the robot fits inside the
%   field there.  The route goes from the robot (from the nearest free
%   cell if the robot's own is not free) to the goal's cell (or the
%   nearest free cell within rad_nz of the goal), and is shortened by
%   pulling the string: a corner is kept only where the straight segment
%   past it would come closer than Margin / 2 to an obstacle.  Result is
%   route(Waypoints), the corners before the goal as p(X, Y) (empty when
%   the way is straight), or no_route(Reason).  Fails without the world
%   option or robot(X, Y) and goal(X, Y) in Situation.

plan_route(Agent, Situation, Extra, Margin, Result) :-
    plan_route_own(Agent, Situation, Extra, Margin, Result0, _),
    Result = Result0.

%   plan_route_own(+Agent, +Situation, +Extra, +Margin, -Result, -Own):
%   plan_route/5, and Own is `true` if the route was searched from the
%   robot's own cell to the goal's own cell (neither taken from a free
%   cell near it), else `false`.  The mission's last plan is kept in its
%   store (the state's third argument) with what it was made from
%   besides the mission's world, statics and plan settings, which do not
%   change: Extra, Margin, the robot's and the goal's position; a plan
%   asked for again from the same is not made again (the goal verdict's
%   and the plan_ahead meta-rule's, the same tick:
%   no_route_with_contact/3).  One plan a mission: the store does not
%   grow.

plan_route_own(Agent, Situation, Extra, Margin, Result, Own) :-
    setting(Agent, world, world(L, W, R, _, _, _, _, _, NZ)),
    setting(Agent, plan, plan(Res, _, _, _)),
    setting(Agent, statics, Statics),
    memberchk(robot(RX, RY), Situation),
    memberchk(goal(GX, GY), Situation),
    mission_state_term(Agent, State),
    !,
    (   arg(3, State, plan(Extra0, Margin0, RX0, RY0, GX0, GY0, Result0, Own0)),
        Extra0 == Extra, Margin0 == Margin,
        RX0 == RX, RY0 == RY, GX0 == GX, GY0 == GY
    ->  Result = Result0, Own = Own0
    ;   plan_undone(Extra, Statics, L, W, R, NZ, Res, Margin, RX, RY, GX, GY, Result1, Own1),
        nb_setarg(3, State, plan(Extra, Margin, RX, RY, GX, GY, Result1, Own1)),
        Result = Result1, Own = Own1
    ).

%   plan_undone(+Extra, +Statics, ..., -Result, -Own): plan_grid_route/14
%   on the shared grid of the field's shape (shared_grid/6), every mark
%   it makes in the grid undone when it is done: the plan runs inside
%   findall/3, which copies out the result and backtracks over the
%   marks (bound cells and setarg/3, both trailed); catch/3 undoes them
%   as well before an error goes on.  So the grid is left as it was
%   made, free but for its frame, for the next plan.

plan_undone(Extra, Statics, L, W, R, NZ, Res, Margin, RX, RY, GX, GY, Result, Own) :-
    catch(findall(Result0-Own0,
                  once(plan_grid_route(Extra, Statics, L, W, R, NZ, Res, Margin, RX, RY, GX, GY,
                                       Result0, Own0)),
                  [Result-Own]),
          E, throw(E)).

plan_grid_route(Extra, Statics, L, W, R, NZ, Res, Margin, RX, RY, GX, GY, Result, Own) :-
    append(Extra, Statics, Os),
    NX is max(1, floor(L / Res)), NY is max(1, floor(W / Res)),
    I0 is max(0, ceiling(R / Res - 0.5)), I1 is min(NX - 1, floor((L - R) / Res - 0.5)),
    J0 is max(0, ceiling(R / Res - 0.5)), J1 is min(NY - 1, floor((W - R) / Res - 0.5)),
    shared_grid(Res, I0, I1, J0, J1, Grid),
    mark_discs(Os, Grid, R, Margin),
    (   free_cell_near(Grid, RX, RY, 0.6, Start)
    ->  (   free_cell_near(Grid, GX, GY, NZ, Goal)
        ->  (   own_cell(Start, RX, RY, Res), own_cell(Goal, GX, GY, Res)
            ->  Own = true
            ;   Own = false
            ),
            (   astar(Grid, Start, Goal, Cells)
            ->  Clear is R + Margin / 2,
                route_points(Grid, Cells, RX, RY, GX, GY, Points),
                pull_string(Points, Os, Clear, [_|Pulled]),
                (   append(WPs1, [p(LX, LY)], Pulled), LX =:= GX, LY =:= GY
                ->  WPs0 = WPs1
                ;   WPs0 = Pulled
                ),
                maplist_round(WPs0, WPs),
                Result = route(WPs)
            ;   format(atom(Why), 'no route round the obstacles (grid ~2f m, margin ~2f m)', [Res, Margin]),
                Result = no_route(Why)
            )
        ;   format(atom(Why), 'the goal is enclosed: no free cell within ~2f m of it (margin ~2f m)', [NZ, Margin]),
            Result = no_route(Why), Own = false
        )
    ;   format(atom(Why), 'the robot is hemmed in: no free cell within 0.60 m (margin ~2f m)', [Margin]),
        Result = no_route(Why), Own = false
    ).

%   own_cell(+Cell, +X, +Y, +Res): Cell is the one (X, Y) lies in.

own_cell(c(I, J), X, Y, Res) :-
    I =:= floor(X / Res),
    J =:= floor(Y / Res).

maplist_round([], []).
maplist_round([p(X0, Y0)|Ps0], [p(X, Y)|Ps]) :-
    X is round(X0 * 1000) / 1000,
    Y is round(Y0 * 1000) / 1000,
    maplist_round(Ps0, Ps).

%   new_grid(+Res, +I0, +I1, +J0, +J1, -Grid): the planner's grid of
%   Res cells, grid(W, Off, Res, I0, I1, J0, J1, B), the cells (I, J)
%   the robot fits in, I0 =< I =< I1, J0 =< J =< J1, all free.  Cell
%   (I, J) is B's argument K = J * W + I + Off (cell_key/4): the box of
%   those cells in rows of W, (I0, J0) at K = W + 2, inside a frame of
%   cells marked 1, an obstacle's mark: a neighbour the search looks at
%   outside the box is a frame cell, closed to it as an obstacle's cell
%   is, so the search tests no bounds and finds a neighbour's key by
%   adding the same offset to every cell's (+-1, +-W).  W is at least
%   twice the box's width less one, so that K - GK, a cell's key less
%   the goal's, names the cell's offset from the goal (the heuristic's
%   table, heuristic_table/4).  The cells' marks in B: unbound a free
%   cell, 1 an obstacle's (mark_disc/4) or the frame's; during the
%   search, a float an open cell's cost so far (its g), 2 a closed one.

new_grid(Res, I0, I1, J0, J1, grid(W, Off, Res, I0, I1, J0, J1, B)) :-
    BW is max(1, I1 - I0 + 1), BH is max(1, J1 - J0 + 1),
    W is max(BW + 2, 2 * BW - 1),
    Off is (1 - J0) * W - I0 + 2,
    N is (BH + 2) * W,
    functor(B, cells, N),
    Top is (BH + 1) * W,
    Row0B is BW + 2,
    frame_row(1, Row0B, B),                     % row 0, below the box
    TopA is Top + 1, TopB is Top + BW + 2,
    frame_row(TopA, TopB, B),                   % the row above it
    frame_sides(1, BH, W, BW, B).               % the columns either side

frame_row(K, KB, B) :-
    (   K > KB
    ->  true
    ;   arg(K, B, 1),
        K1 is K + 1,
        frame_row(K1, KB, B)
    ).

frame_sides(R, BH, W, BW, B) :-
    (   R > BH
    ->  true
    ;   KA is R * W + 1, KB is KA + BW + 1,
        arg(KA, B, 1), arg(KB, B, 1),
        R1 is R + 1,
        frame_sides(R1, BH, W, BW, B)
    ).

%   shared_grid(+Res, +I0, +I1, +J0, +J1, -Grid): new_grid/6's grid,
%   made once for each shape and kept (a global variable, in each thread
%   its own), not copied: a plan on it must undo its marks (plan_undone/14).
%   A plan of the same field then finds its frame made: the frame's some
%   three hundred marks are most of the cost of a grid (functor/3 of its
%   cells is a fraction of a microsecond).

shared_grid(Res, I0, I1, J0, J1, Grid) :-
    Shape = shape(Res, I0, I1, J0, J1),
    (   nb_current('$qlkb_cognitive_grid', g(Shape0, Grid0)),
        Shape0 == Shape
    ->  Grid = Grid0
    ;   new_grid(Res, I0, I1, J0, J1, Grid1),
        nb_setval('$qlkb_cognitive_grid', g(Shape, Grid1)),
        nb_getval('$qlkb_cognitive_grid', g(_, Grid))     % the stored copy
    ).

%   cell_key(+Grid, +I, +J, -K): the argument of Grid's marks that is
%   cell (I, J)'s.

cell_key(grid(W, Off, _, _, _, _, _, _), I, J, K) :-
    K is J * W + I + Off.

%   key_cell(+Grid, +K, -I, -J): the cell whose argument K is.

key_cell(grid(W, _, _, I0, _, J0, _, _), K, I, J) :-
    I is (K - 2) mod W + I0,
    J is (K - 2) // W - 1 + J0.

%   mark_discs(+Obstacles, +Grid, +R, +Margin): the cells closer than
%   R + Margin to an obstacle's surface marked.  The marks (1) here and
%   the frame's (new_grid/6) bind free cells (no nb_setarg/3, which
%   copies and is a call each), in a plain recursion, not forall/2,
%   which would undo them: they are made before any choice point of the
%   plan, and are never changed (the search changes free cells only).

mark_discs([], _, _, _).
mark_discs([o(X, Y, Ro)|Os], Grid, R, Margin) :-
    !,
    C is Ro + R + Margin,
    mark_disc(Grid, X, Y, C),
    mark_discs(Os, Grid, R, Margin).
mark_discs([_|Os], Grid, R, Margin) :-      % not an o/3: member/2 skipped it
    mark_discs(Os, Grid, R, Margin).

mark_disc(grid(W, Off, Res, I0, I1, J0, J1, B), X, Y, C) :-
    IA is max(I0, floor((X - C) / Res)), IB is min(I1, floor((X + C) / Res)),
    JA is max(J0, floor((Y - C) / Res)), JB is min(J1, floor((Y + C) / Res)),
    C2 is C * C,
    rows_squares(JA, JB, Res, Y, CY2s),
    mark_columns(IA, IB, JA, CY2s, W, Off, Res, X, C2, B).

%   The cells (I, J), IA =< I =< IB, JA =< J =< JB, whose centre is
%   closer than sqrt(C2) to (X, Y), marked: loops written out (no
%   between/3 and forall/2, whose arithmetic would be called, not
%   compiled).  A cell's test is CX * CX + CY * CY < C2, CX and CY its
%   centre's offsets from (X, Y); CY * CY is computed once per row
%   (rows_squares/5) and CX * CX once per column, the same products the
%   test would compute for each cell, so the same sums.

rows_squares(J, JB, Res, Y, CY2s) :-
    (   J > JB
    ->  CY2s = []
    ;   CY is (J + 0.5) * Res - Y,
        CY2 is CY * CY,
        CY2s = [CY2|CY2s1],
        J1 is J + 1,
        rows_squares(J1, JB, Res, Y, CY2s1)
    ).

mark_columns(I, IB, JA, CY2s, W, Off, Res, X, C2, B) :-
    (   I > IB
    ->  true
    ;   CX is (I + 0.5) * Res - X,
        CX2 is CX * CX,
        KI is I + Off,
        mark_cells(CY2s, JA, KI, CX2, W, C2, B),
        I1 is I + 1,
        mark_columns(I1, IB, JA, CY2s, W, Off, Res, X, C2, B)
    ).

mark_cells([], _, _, _, _, _, _).
mark_cells([CY2|CY2s], J, KI, CX2, W, C2, B) :-
    (   CX2 + CY2 < C2
    ->  K is J * W + KI,
        arg(K, B, 1)                    % free, or 1 already
    ;   true
    ),
    J1 is J + 1,
    mark_cells(CY2s, J1, KI, CX2, W, C2, B).

cell_free(Grid, I, J) :-
    Grid = grid(_, _, _, I0, I1, J0, J1, B),
    I >= I0, I =< I1, J >= J0, J =< J1,
    cell_key(Grid, I, J, K),
    arg(K, B, V),
    var(V).

cell_centre(grid(_, _, Res, _, _, _, _, _), I, J, X, Y) :-
    X is (I + 0.5) * Res, Y is (J + 0.5) * Res.

%   free_cell_near(+Grid, +X, +Y, +Radius, -Cell): the point's own cell
%   if it is free, else the free cell nearest to it within Radius.

free_cell_near(Grid, X, Y, Radius, c(I, J)) :-
    Grid = grid(_, _, Res, _, _, _, _, _),
    I00 is floor(X / Res), J00 is floor(Y / Res),
    (   cell_free(Grid, I00, J00)
    ->  I = I00, J = J00
    ;   Grid = grid(W, Off, _, I0, I1, J0, J1, B),
        Rc is ceiling(Radius / Res),
        IA is max(I0, I00 - Rc), IB is min(I1, I00 + Rc),
        JA is max(J0, J00 - Rc), JB is min(J1, J00 + Rc),
        near_columns(IA, IB, JA, JB, W, Off, Res, B, X, Y, Radius, none, b(_, c(I, J)))
    ).

%   near_columns(+I, +IB, +JA, +JB, +W, +Off, +Res, +B, +X, +Y, +Radius,
%   +Best0, -Best): the free cells (cell_free/3) of columns I..IB, rows
%   JA..JB, all inside the grid's box, whose centre is within Radius of
%   (X, Y), looked at column by column, each column row by row: Best is
%   b(D, Cell), the nearest, D its distance, the first looked at of
%   those equally near (as a stable sort of them all by distance would
%   give), or Best0 (`none`) if none is nearer.  Loops written out, the
%   arithmetic compiled (no findall/3 of between/3, whose goals are
%   called), the cells' keys as cell_key/4's.

near_columns(I, IB, JA, JB, W, Off, Res, B, X, Y, Radius, Best0, Best) :-
    (   I > IB
    ->  Best = Best0
    ;   KI is I + Off,
        near_rows(JA, JB, I, KI, W, Res, B, X, Y, Radius, Best0, Best1),
        I1 is I + 1,
        near_columns(I1, IB, JA, JB, W, Off, Res, B, X, Y, Radius, Best1, Best)
    ).

near_rows(J, JB, I, KI, W, Res, B, X, Y, Radius, Best0, Best) :-
    (   J > JB
    ->  Best = Best0
    ;   K is J * W + KI,
        arg(K, B, V),
        (   var(V),
            CX is (I + 0.5) * Res, CY is (J + 0.5) * Res,
            distance(X, Y, CX, CY, D), D =< Radius,
            (   Best0 = b(D0, _)
            ->  D < D0
            ;   true
            )
        ->  Best1 = b(D, c(I, J))
        ;   Best1 = Best0
        ),
        J1 is J + 1,
        near_rows(J1, JB, I, KI, W, Res, B, X, Y, Radius, Best1, Best)
    ).

%   astar(+Grid, +Start, +Goal, -Cells): the cells c(I, J) of a shortest
%   8-connected path from Start to Goal, both included.

astar(Grid, Start, Goal, Cells) :-
    astar_search(Grid, Start, Goal, SK, GK, Parents),
    path_cells(GK, SK, Parents, Grid, [], Cells).

%   astar_search(+Grid, +Start, +Goal, -SK, -GK, -Parents): the search,
%   which leaves its marks in Grid's cells (2 the closed ones, a float
%   an open one's g) and each reached cell's parent's key in Parents;
%   SK and GK are Start's and Goal's keys.

astar_search(Grid, c(SI, SJ), c(GI, GJ), SK, GK, Parents) :-
    Grid = grid(W, _, Res, _, _, _, _, B),
    functor(B, _, N),
    functor(Parents, p, N),
    cell_key(Grid, SI, SJ, SK),
    cell_key(Grid, GI, GJ, GK),
    heuristic_table(Grid, HT, HX, Centre),
    HC is Centre - GK,
    setarg(SK, B, 0.0),
    heuristic(GI, GJ, Res, SI, SJ, H0),
    SR is 1.0 * Res, SD is 1.4142135623730951 * Res,    % a step's cost, straight and diagonal
    astar_loop(t(SK, H0, []), W, B, Parents, HT, HC, HX, SR, SD, GK).

%   heuristic_table(+Grid, -HT, -HX, -Centre): the heuristic's table of
%   Grid's geometry: HT's argument Centre + DY * W + DX is the heuristic
%   (heuristic/6) of a cell DX columns and DY rows off the goal, |DX|
%   and |DY| less than the box's width and height, or unbound until it
%   is first needed (heuristic_entry/4 computes it then, with HX).  So
%   the search finds a cell K's heuristic as HT's argument K + Centre -
%   GK (GK the goal's key): the same float heuristic/6 gives, computed
%   once per offset from the goal instead of once each time a cell's g
%   improves.  The table depends on Res and the grid's shape only, not
%   on the obstacles or the goal: it is kept (a global variable, in
%   each thread its own) for the next plan on a grid of the same shape.

heuristic_table(grid(W, _, Res, I0, I1, J0, J1, _), HT, HX, Centre) :-
    BW is max(1, I1 - I0 + 1), BH is max(1, J1 - J0 + 1),
    HX = hx(Res, W, BW, BH),
    Centre is (BH - 1) * W + BW,
    (   nb_current('$qlkb_cognitive_heuristic', h(HX0, HT0)),
        HX0 == HX
    ->  HT = HT0
    ;   N is (2 * BH - 1) * W,
        functor(HT1, h, N),
        nb_setval('$qlkb_cognitive_heuristic', h(HX, HT1)),
        nb_getval('$qlkb_cognitive_heuristic', h(_, HT))   % the stored copy, to fill in place
    ).

%   heuristic_entry(+HX, +HT, +HK, -H): H is HT's argument HK, the
%   heuristic of the cell DX columns and DY rows off the goal, computed
%   as heuristic/6 does (of the same integers |DX|, |DY|) and stored.

heuristic_entry(hx(Res, W, BW, BH), HT, HK, H) :-
    DX is (HK - 1) mod W - (BW - 1),
    DY is (HK - 1) // W - (BH - 1),
    heuristic(0, 0, Res, DX, DY, H),
    nb_setarg(HK, HT, H).

%   improve(+NK, +K, +NG, ...): cell NK's g is NG now, reached from K:
%   NG and K stored, and NK added to the open set with NG plus its
%   heuristic.
%   The search's marks and parents are changed with setarg/3, not
%   nb_setarg/3: no copy of each float g, and none of it left for the
%   garbage collector (nb_setarg/3's copies cannot be reclaimed by
%   backtracking).  Nothing backtracks into the search: astar/4 runs
%   forward to the goal, and its caller reads the parents before
%   anything fails (the changes would be undone only for a search that
%   fails, whose marks nothing reads).

improve(NK, K, NG, B, Parents, HT, HC, HX, H0, H) :-
    setarg(NK, B, NG),
    setarg(NK, Parents, K),
    HK is NK + HC,
    arg(HK, HT, HN0),
    (   var(HN0)
    ->  heuristic_entry(HX, HT, HK, HN)
    ;   HN = HN0
    ),
    F is NG + HN,
    heap_add(H0, F, NK, H).

%   relax_straight(+NK, +V, ...): the straight neighbour NK, its mark V,
%   of the cell K being expanded, its g G: open to relax when V is
%   unbound (first reached) or a float (its g so far) greater than G
%   plus the step's cost S; an obstacle's, the frame's and a closed cell
%   (1, 2) are not.

relax_straight(NK, V, K, NG, B, Parents, HT, HC, HX, H0, H) :-
    (   var(V)
    ->  improve(NK, K, NG, B, Parents, HT, HC, HX, H0, H)
    ;   float(V),
        NG < V
    ->  improve(NK, K, NG, B, Parents, HT, HC, HX, H0, H)
    ;   H = H0
    ).

%   relax_diagonal(+NK, +VA, +VB, ...): the same for a diagonal
%   neighbour, which the move reaches only if neither cell whose corner
%   it cuts, their marks VA and VB, is an obstacle's (a corner is always
%   in the box when NK is).

relax_diagonal(NK, VA, VB, K, NG, B, Parents, HT, HC, HX, H0, H) :-
    arg(NK, B, V),
    (   var(V),
        VA \== 1, VB \== 1
    ->  improve(NK, K, NG, B, Parents, HT, HC, HX, H0, H)
    ;   float(V),
        VA \== 1, VB \== 1,
        NG < V
    ->  improve(NK, K, NG, B, Parents, HT, HC, HX, H0, H)
    ;   H = H0
    ).

%   The open set: a pairing heap, t(Key, Priority, SubHeaps) or nil, the
%   very heap of library(heaps) (its meld and pairing, so the same
%   entries come out in the same order), without its size count and
%   wrapper, and its melds written out (the priorities are floats, for
%   which < is @<).

heap_add(H0, P, X, Q) :-
    (   H0 = t(Y, Py, Sub)
    ->  (   Py < P
        ->  Q = t(Y, Py, [t(X, P, [])|Sub])
        ;   Q = t(X, P, [H0])
        )
    ;   Q = t(X, P, [])                 % H0 is nil
    ).

heap_meld(L, R, Q) :-
    L = t(X, Px, SubL),
    R = t(Y, Py, SubR),
    (   Px < Py
    ->  Q = t(X, Px, [R|SubL])
    ;   Q = t(Y, Py, [L|SubR])
    ).

inline_goal(heap_meld(_, _, _)).

%   heap_pairing(+SubHeaps, -Heap): library(heaps)' pairing: the first
%   two melded, melded with the pairing of the rest (one call for each
%   two sub-heaps, the melds inline).

heap_pairing([], nil).
heap_pairing([Q0|Qs], Q) :-
    (   Qs = [Q1|Qs1]
    ->  heap_meld(Q0, Q1, Q2),
        (   Qs1 == []
        ->  Q = Q2
        ;   heap_pairing(Qs1, Q3),
            heap_meld(Q2, Q3, Q)
        )
    ;   Q = Q0
    ).

%   heuristic(+GI, +GJ, +Res, +I, +J, -H): the search's estimate of the
%   cost from cell (I, J) to the goal's (GI, GJ): the octile distance
%   (the length of the shortest 8-connected way with nothing in it),
%   made a millionth larger, so that of two open cells with the same
%   g + octile distance the one nearer the goal (the larger g) is
%   popped first.  On an 8-connected grid the cells with equal f are
%   many (every shortest way is one), and the plain octile distance
%   pops most of them; the millionth breaks the ties towards the goal,
%   and the search pops about a third as many cells (125 to 37 a plan
%   on the 40 plans of a lockstep replay, a scratch count).  The route stays a shortest one:
%   the search (which reopens no closed cell) finds a way at most a
%   millionth of the estimate longer than the shortest, 7.3 um on the
%   F180 field's diagonal, and two ways' lengths differ by
%   Res * |A + B * sqrt(2)|, A and B whole numbers of steps, at least
%   0.005 Res (0.5 mm) for ways of up to a hundred diagonal steps.

heuristic(GI, GJ, Res, I, J, H) :-
    DX is abs(I - GI), DY is abs(J - GJ),
    H is Res * (max(DX, DY) + 0.41421356237309503 * min(DX, DY)) * 1.000001.

%   The search, written out for speed (it is most of a plan's time): the
%   eight neighbours are relaxed in the same order as ever (east, west,
%   north, south, then the diagonals), each test inline; the arithmetic
%   is the same, so the heap sees the same entries in the same order.
%   The one-clause predicates it calls for each neighbour (relax_straight/11,
%   relax_diagonal/12, improve/10, heap_add/4, defined above) are compiled
%   inline: their clause's body in place of the call (inline_goal/1), the
%   same goals without a call for each of a node's eight neighbours.  So
%   is expand_cell/12, the expansion of a popped cell, below, into the
%   loop, astar_loop/10: the loop's other branches (the goal, a cell
%   closed already, a few pops a plan) then set the expansion's many
%   variables, which costs less than a call for each expansion.  The
%   marks of the four straight neighbours, read before they are
%   relaxed, are the corners'
%   of the diagonal moves: relaxing a cell does not make it an
%   obstacle's, so they are the marks the corner test would read.

inline_goal(improve(_, _, _, _, _, _, _, _, _, _)).
inline_goal(relax_straight(_, _, _, _, _, _, _, _, _, _, _)).
inline_goal(relax_diagonal(_, _, _, _, _, _, _, _, _, _, _, _)).
inline_goal(heap_add(_, _, _, _)).

expand_cell(K, G, W, B, Parents, HT, HC, HX, SR, SD, GK, Heap1) :-
    KE is K + 1, KW is K - 1, KN is K + W, KS is K - W,
    arg(KE, B, VE), arg(KW, B, VW), arg(KN, B, VN), arg(KS, B, VS),
    GS is G + SR,                       % a straight neighbour's g through K
    relax_straight(KE, VE, K, GS, B, Parents, HT, HC, HX, Heap1, H1),
    relax_straight(KW, VW, K, GS, B, Parents, HT, HC, HX, H1, H2),
    relax_straight(KN, VN, K, GS, B, Parents, HT, HC, HX, H2, H3),
    relax_straight(KS, VS, K, GS, B, Parents, HT, HC, HX, H3, H4),
    KNE is KN + 1, KSE is KS + 1, KNW is KN - 1, KSW is KS - 1,
    GD is G + SD,                       % a diagonal one's
    relax_diagonal(KNE, VE, VN, K, GD, B, Parents, HT, HC, HX, H4, H5),
    relax_diagonal(KSE, VE, VS, K, GD, B, Parents, HT, HC, HX, H5, H6),
    relax_diagonal(KNW, VW, VN, K, GD, B, Parents, HT, HC, HX, H6, H7),
    relax_diagonal(KSW, VW, VS, K, GD, B, Parents, HT, HC, HX, H7, Heap2),
    astar_loop(Heap2, W, B, Parents, HT, HC, HX, SR, SD, GK).

inline_goal(expand_cell(_, _, _, _, _, _, _, _, _, _, _, _)).

astar_loop(t(K, _, Sub), W, B, Parents, HT, HC, HX, SR, SD, GK) :-
    heap_pairing(Sub, Heap1),
    (   K =:= GK
    ->  true
    ;   arg(K, B, G), float(G)          % open: its g (2 once closed, a popped cell is never an obstacle's)
    ->  setarg(K, B, 2),
        expand_cell(K, G, W, B, Parents, HT, HC, HX, SR, SD, GK, Heap1)
    ;   astar_loop(Heap1, W, B, Parents, HT, HC, HX, SR, SD, GK)
    ).

path_cells(K, SK, _, Grid, Acc, [c(I, J)|Acc]) :-
    K =:= SK,
    !,
    key_cell(Grid, K, I, J).
path_cells(K, SK, Parents, Grid, Acc, Cells) :-
    key_cell(Grid, K, I, J),
    arg(K, Parents, P),
    path_cells(P, SK, Parents, Grid, [c(I, J)|Acc], Cells).

%   route_points(+Grid, +Cells, +RX, +RY, +GX, +GY, -Points): the robot,
%   the centres of the path's cells after its own, and the goal in place
%   of its own cell's centre.

route_points(Grid, [c(SI, SJ)|Cells], RX, RY, GX, GY, [p(RX, RY)|Points]) :-
    Grid = grid(_, _, Res, _, _, _, _, _),
    (   SI =:= floor(RX / Res), SJ =:= floor(RY / Res)
    ->  Rest = Cells
    ;   Rest = [c(SI, SJ)|Cells]
    ),
    cells_points(Grid, Rest, GX, GY, Points).

cells_points(_, [], GX, GY, [p(GX, GY)]).
cells_points(Grid, [c(I, J)], GX, GY, Points) :-
    !,
    Grid = grid(_, _, Res, _, _, _, _, _),
    (   I =:= floor(GX / Res), J =:= floor(GY / Res)
    ->  Points = [p(GX, GY)]
    ;   cell_centre(Grid, I, J, X, Y),
        Points = [p(X, Y), p(GX, GY)]
    ).
cells_points(Grid, [c(I, J)|Cells], GX, GY, [p(X, Y)|Points]) :-
    cell_centre(Grid, I, J, X, Y),
    cells_points(Grid, Cells, GX, GY, Points).

%   pull_string(+Points, +Obstacles, +Clear, -Pulled): the first point,
%   then only the corners the straight way cannot cut, then the last:
%   from each corner kept, A, the next point is dropped while the
%   segment from A to the one after it is clear (line_clear/6, written
%   out below).

pull_string([P], _, _, [P]) :- !.
pull_string([P0|Ps], Os, Clear, [P0|Pulled]) :-
    bands(Os, Clear, Bs),
    P0 = p(AX, AY),
    pull(AX, AY, Ps, Bs, Pulled).

%   bands(+Obstacles, +Clear, -Bands): each o(X, Y, R) as b(X, Y, L, M2,
%   XL, XH, YL, YH), L the square line_clear/6 compares a segment's
%   squared gap with, (R + Clear) * (R + Clear): the same float, computed
%   once per obstacle instead of once per obstacle and segment; M2 the
%   square of near_line/8's bound M, R + Clear and a micrometre; XL..YH
%   the box of half-width M round the obstacle's centre.

bands([], _, []).
bands([O|Os], Clear, Bs) :-
    (   O = o(X, Y, R)
    ->  L is (R + Clear) * (R + Clear),
        M is R + Clear + 1.0e-6,
        M2 is M * M,
        XL is X - M, XH is X + M, YL is Y - M, YH is Y + M,
        Bs = [b(X, Y, L, M2, XL, XH, YL, YH)|Bs1]
    ;   Bs = Bs1                        % line_clear/6's member/2 skips it
    ),
    bands(Os, Clear, Bs1).

pull(_, _, [P], _, [P]) :- !.
pull(AX, AY, [P1|Ps], Bs, Out) :-
    Ps = [p(BX, BY)|_],
    DX is BX - AX, DY is BY - AY,
    L2 is DX * DX + DY * DY,
    (   bands_clear(Bs, AX, AY, BX, BY, DX, DY, L2)
    ->  pull(AX, AY, Ps, Bs, Out)
    ;   Out = [P1|Out1],
        P1 = p(X1, Y1),
        pull(X1, Y1, Ps, Bs, Out1)
    ).

%   bands_clear(+Bands, +AX, +AY, +BX, +BY, +DX, +DY, +L2): line_clear/6
%   of the segment from (AX, AY) to (BX, BY), by (DX, DY), L2 its squared
%   length: no band whose centre's squared gap to it is less than its L.
%   The gap is segment_gap2/8's, its steps' arithmetic fused into fewer
%   is/2 (the same float operations in the same order, fewer floats
%   stored).  A band whose box lies beyond both ends on an axis, or whose
%   centre is farther from the segment's line than its band and a
%   micrometre (near_line/8), is clear for certain and not tested: the
%   box by comparisons alone, the line by a cross product.

bands_clear([], _, _, _, _, _, _, _).
bands_clear([b(X, Y, L, M2, XL, XH, YL, YH)|Bs], AX, AY, BX, BY, DX, DY, L2) :-
    (   (   XH < AX, XH < BX            % the box beyond both ends: west, east, south, north
        ;   XL > AX, XL > BX
        ;   YH < AY, YH < BY
        ;   YL > AY, YL > BY
        )
    ->  true
    ;   C is DX * (Y - AY) - DY * (X - AX),
        C * C > M2 * L2                 % farther from the line than the band and a micrometre (near_line/8)
    ->  true
    ;   (   L2 =:= 0
        ->  T = 0.0
        ;   T is max(0.0, min(1.0, ((X - AX) * DX + (Y - AY) * DY) / L2))
        ),
        PX is AX + T * DX - X,
        PY is AY + T * DY - Y,
        \+ PX * PX + PY * PY < L
    ),
    bands_clear(Bs, AX, AY, BX, BY, DX, DY, L2).
