/*  Tests for the cognitive level (prolog/cognitive.pl).

    Run from any directory with

        swipl -g run_tests -t halt prolog/tests/test_cognitive.plt

    The tests use the real KBs of kbs/ (goto_ball_500000 for the goals,
    escape_500000 for the escape), found relative to this file.  The
    percepts and situations are made up here.  Every tick goes through
    checked_tick/4, which also checks the invariants of tick/4: it is
    det, the Command is well formed, a meta-rule fires at most once (and
    at most three fire), the events of the tick are exactly what
    mission_log/2 gains, the Command's mode is the mission's mode, a
    mission is done exactly when no goal is left, Advance is true
    exactly when goal_reached fired (last, with Action stop), and a
    detour move is made only in a detour.

    A percept `blind(Zone, D)` has no quadrants: no rule of the goal KB
    matches it, so the instinctive level says stop (no_rule) without a
    change of zone.  One test (detour_collision_not_clear) writes a
    variant of goto_ball_500000 to a temporary file, whose collision
    rule moves instead of saying stop.

    Decisions of the KBs used below (state = target quadrant/obstacle
    quadrant of a not_safe percept):

        goto_ball_500000: not_safe r1/r3 -> east (rule_3, 0.7384)
                          safe -> the target direction (rule_17, 0.5078)
                          victory -> success (rule_18), collision -> stop (rule_19)
        escape_500000:    not_safe r2/r3 -> north (rule_7, 0.7703)
                          not_safe r1/r1 -> west (rule_1, 0.6544)
                          safe -> success (rule_17), collision -> stop (rule_19)
*/

:- module(test_cognitive, []).

:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(random)).
:- use_module(library(heaps)).
:- use_module('../instinctive').
:- use_module('../cognitive').

:- dynamic test_dir/1.

:- prolog_load_context(directory, Dir),
   retractall(test_dir(_)),
   assertz(test_dir(Dir)).


                 /*******************************
                 *           HELPERS            *
                 *******************************/

goal_kb(goto_ball_500000).
escape_kb(escape_500000).

kb_path(Name, Path) :-
    test_dir(Dir),
    atomic_list_concat([Dir, '/../../kbs/', Name, '.pl'], Path0),
    absolute_file_name(Path0, Path).

load_kbs :-
    goal_kb(G), escape_kb(E),
    kb_path(G, GP), load_kb(GP, G),
    kb_path(E, EP), load_kb(EP, E).

unload_kbs :-
    forall(( member(KB, [goto_ball_500000, escape_500000]),
             loaded_kb(KB, _)
           ),
           unload_kb(KB)).

agents([t1, t2, a1, a2, nobody]).

end_missions :-
    agents(As),
    maplist(end_mission, As).

unit_setup :-
    end_missions,
    load_kbs.

unit_cleanup :-
    end_missions,
    unload_kbs.

%   Missions used by the tests.

one_goal([goal(ball, goto_ball_500000)]).
two_goals([goal(ball, goto_ball_500000), goal(post, goto_ball_500000)]).
three_goals([goal(ball, goto_ball_500000), goal(post, goto_ball_500000),
             goal(home, goto_ball_500000)]).

start(Agent, Options) :-
    one_goal(Goals),
    start_mission(Agent, Goals, Options).

start_escape(Agent, Options) :-
    start(Agent, [escape_kb(escape_500000)|Options]).

%   percept(+Spec, -Percept)

percept(safe(D), [robot(zone, safe), target(direction, D)]).
percept(not_safe(TQ, OQ, D),
        [robot(zone, not_safe), target(quadrant, TQ), obstacle(quadrant, OQ),
         target(direction, D)]).
percept(collision(TQ, OQ, D),
        [robot(zone, collision), target(quadrant, TQ), obstacle(quadrant, OQ),
         target(direction, D)]).
percept(victory, [robot(zone, victory), target(direction, east)]).
percept(blind(Zone, D), [robot(zone, Zone), target(direction, D)]).   % no quadrants: no rule

%   situation(+T, +Overrides, -Situation)
%
%   The situation of tick T: the defaults below, where each term of
%   Overrides replaces the default of the same name and arity, and
%   no(Name/Arity) removes it.  The default escape percept is the
%   not_safe state r2/r3 (escape KB: north, rule_7).

default_situation([ danger_quadrants(0),
                    closest(moving),
                    approaching(false),
                    progress(true),
                    obstacle(direction, north),
                    escape(EP)
                  ]) :-
    percept(not_safe(r2, r3, south), EP).

situation(T, Overrides, [tick(T)|Situation]) :-
    default_situation(Defaults),
    foldl(override, Overrides, Defaults, Situation).

override(no(Name/Arity), S0, S) :-
    !,
    exclude(has_key(Name/Arity), S0, S).
override(New, S0, S) :-
    functor(New, Name, Arity),
    exclude(has_key(Name/Arity), S0, S1),
    append(S1, [New], S).

has_key(Name/Arity, Term) :-
    functor(Term, Name, Arity).

escape_percept(Spec, escape(P)) :-
    percept(Spec, P).

%   step(+Agent, +PerceptSpec, +T, +Overrides, -Command)

step(Agent, Spec, T, Overrides, Command) :-
    percept(Spec, P),
    situation(T, Overrides, S),
    checked_tick(Agent, P, S, Command).

%   checked_tick(+Agent, +Percept, +Situation, -Command)
%
%   tick/4 with its invariants checked.

checked_tick(Agent, Percept, Situation, Command) :-
    mission_log(Agent, Log0),
    call_cleanup(tick(Agent, Percept, Situation, Command0), Det = true),
    assertion(Det == true),
    assertion(well_formed_command(Command0)),
    Command0 = command(Action, Advance, _, Rule, _, Mode, Events),
    findall(M, member(event(M, _), Events), Names),
    assertion(is_set(Names)),               % a meta-rule fires at most once a tick
    length(Names, NEvents),
    assertion(NEvents =< 4),                % at most three rounds of meta-rules, and the shield
    memberchk(tick(T), Situation),
    findall(event(T, M, W), member(event(M, W), Events), Logged),
    mission_log(Agent, Log),
    assertion(append(Log0, Logged, Log)),
    % the mode of the command is the mode of the mission; done has no goals left
    mission_state(Agent, state(StateMode, Goals)),
    assertion(StateMode == Mode),
    assertion(( Mode == done -> Goals == [] ; Goals = [_|_] )),
    % the goal was reached this tick iff goal_reached fired, last, and then
    % the robot holds still
    (   Advance == true
    ->  assertion(last(Names, goal_reached)),
        assertion(Action == stop)
    ;   assertion(\+ memberchk(goal_reached, Names))
    ),
    % a detour move only in a detour
    assertion(( Rule == detour -> Mode = detour(_, _) ; true )),
    Command = Command0.

well_formed_command(command(Action, Advance, KB, Rule, CF, Mode, Events)) :-
    atom(Action),
    memberchk(Action, [north, northeast, east, southeast, south, southwest,
                       west, northwest, stop]),
    memberchk(Advance, [true, false]),
    atom(KB),
    atom(Rule),
    number(CF),
    well_formed_mode(Mode),
    is_list(Events),
    forall(member(E, Events),
           ( E = event(Name, What),
             meta_rule_doc(Name, _),
             atom(What)
           )).

well_formed_mode(go).
well_formed_mode(wait).
well_formed_mode(escape).
well_formed_mode(done).
well_formed_mode(subgoal).
well_formed_mode(approach).
well_formed_mode(unreachable).
well_formed_mode(gave_up).
well_formed_mode(detour(Side, Left)) :-
    memberchk(Side, [left, right]),
    integer(Left).

%   Accessors of command(Action, Advance, KB, Rule, CF, Mode, Events).

action(command(A, _, _, _, _, _, _), A).
advance(command(_, A, _, _, _, _, _), A).
kb(command(_, _, KB, _, _, _, _), KB).
rule(command(_, _, _, R, _, _, _), R).
cf(command(_, _, _, _, CF, _, _), CF).
mode(command(_, _, _, _, _, M, _), M).
events(command(_, _, _, _, _, _, E), E).
event_names(C, Names) :-
    events(C, Events),
    findall(N, member(event(N, _), Events), Names).

approx(X, Y) :-
    abs(X - Y) < 1.0e-6.

%   steps(+Agent, +From, +To, :Spec) runs the ticks From..To; for each T,
%   call(Spec, T, PerceptSpec, Overrides) gives the tick's input.  The
%   last Command is returned by steps/5.

:- meta_predicate steps(+, +, +, 3, -).

steps(Agent, From, To, Spec, Command) :-
    numlist(From, To, Ts),
    foldl(step_spec(Agent, Spec), Ts, none, Command).

step_spec(Agent, Spec, T, _, Command) :-
    call(Spec, T, PSpec, Overrides),
    step(Agent, PSpec, T, Overrides, Command).

%   quiet(+Agent, +From, +To, :Spec, +Expected) runs the ticks From..To
%   as steps/5 does, and checks that the command of each unifies with
%   (a fresh copy of) Expected.

:- meta_predicate quiet(+, +, +, 3, +).

quiet(Agent, From, To, Spec, Expected) :-
    forall(between(From, To, T),
           ( call(Spec, T, PSpec, Overrides),
             step(Agent, PSpec, T, Overrides, C),
             copy_term(Expected, E),
             assertion(C = E)
           )).

%   Inputs for steps/5.

ordinary(_, safe(east), []).
moving_collision(_, collision(r1, r3, northeast), [closest(moving), approaching(false)]).

%   oscillating(+GoalDirection, +T, -Spec, -Overrides): no progress, the
%   zone flips between safe and not_safe every tick, the obstacle is to
%   the north.

oscillating(GD, T, Spec, [progress(false), obstacle(direction, north)]) :-
    (   T mod 2 =:= 1
    ->  Spec = safe(GD)
    ;   Spec = not_safe(r1, r3, GD)
    ).

mission_goals(Agent, Goals) :-
    mission_state(Agent, state(_, Goals)).

mission_mode(Agent, Mode) :-
    mission_state(Agent, state(Mode, _)).


                 /*******************************
                 *        START MISSION         *
                 *******************************/

:- begin_tests(cognitive_start, [setup(unit_setup), cleanup(unit_cleanup)]).

test(empty_goals, error(domain_error(non_empty_mission, []))) :-
    start_mission(t1, [], []).

test(goals_not_a_list, error(type_error(list, goal(ball, goto_ball_500000)))) :-
    start_mission(t1, goal(ball, goto_ball_500000), []).

test(goals_partial_list, error(instantiation_error)) :-
    start_mission(t1, [goal(ball, goto_ball_500000)|_], []).

test(agent_not_an_atom, error(type_error(atom, 42))) :-
    one_goal(Goals),
    start_mission(42, Goals, []).

test(bad_goal,
     [ forall(member(Bad, [ball, goal(ball), goal(ball, kb, extra), goal(1, kb),
                           goal(ball, "kb"), goal(ball, f(kb)), goal(_, kb),
                           goal(ball, _)])),
       error(domain_error(goal(name, kb), _))
     ]) :-
    start_mission(t1, [goal(ball, goto_ball_500000), Bad], []).

test(bad_goal_culprit, error(domain_error(goal(name, kb), goal(1, kb)))) :-
    start_mission(t1, [goal(ball, goto_ball_500000), goal(1, kb)], []).

test(failed_start_keeps_mission, [cleanup(end_mission(t1))]) :-
    two_goals(Goals),
    start_mission(t1, Goals, []),
    catch(start_mission(t1, [], []), error(domain_error(_, _), _), true),
    catch(start_mission(t1, [bad], []), error(domain_error(_, _), _), true),
    mission_state(t1, State),
    assertion(State == state(go, Goals)).

test(initial_state, [cleanup(end_mission(t1)), true(State-Log == state(go, Goals)-[])]) :-
    three_goals(Goals),
    start_mission(t1, Goals, []),
    mission_state(t1, State),
    mission_log(t1, Log).

test(restart_forgets, [cleanup(end_mission(t1))]) :-
    start_escape(t1, []),
    step(t1, victory, 1, [], _),
    assertion(mission_mode(t1, done)),
    two_goals(Goals),
    start_mission(t1, Goals, []),
    mission_state(t1, State),
    mission_log(t1, Log),
    assertion(State == state(go, Goals)),
    assertion(Log == []).

test(end_mission_forgets) :-
    start(t1, []),
    step(t1, victory, 1, [], _),
    end_mission(t1),
    assertion(\+ mission_state(t1, _)),
    assertion(mission_log(t1, [])).

test(counters_inspectable, [cleanup(end_mission(t1))]) :-
    start(t1, []),
    mission_counters(t1, C0),
    assertion(C0 == [goal_index-0, stop_ticks-0, flat_ticks-0, flips-0, stale-0, level-0, plans-0,
                     failed_side-[]]),
    step(t1, safe(east), 1, [progress(false)], _),
    step(t1, not_safe(r1, r3, east), 2, [progress(false)], _),
    mission_counters(t1, C),
    assertion(memberchk(stale-2, C)),
    assertion(memberchk(flat_ticks-2, C)),
    assertion(memberchk(flips-1, C)),
    assertion(memberchk(last_zone-not_safe, C)).

test(counters_of_no_mission, error(existence_error(mission, nobody))) :-
    mission_counters(nobody, _).

test(ticks_change_no_clause, [cleanup(end_mission(t1))]) :-
    % the counters are kept in place: ticks without a switch assert and retract nothing
    % (no dynamic predicate of the module is modified: its last_modified_generation stays)
    start(t1, []),
    step(t1, safe(east), 1, [], _),
    clause_counts(N0),
    forall(between(2, 20, T), step(t1, safe(east), T, [progress(false)], _)),  % stale, flat_ticks count
    clause_counts(N),
    assertion(N == N0).

clause_counts(Generations) :-
    findall(Name/Arity-G,
            ( predicate_property(cognitive:Head, dynamic),
              functor(Head, Name, Arity),
              predicate_property(cognitive:Head, last_modified_generation(G))
            ),
            Generations).

test(end_mission_unknown_agent) :-
    end_mission(nobody).

test(meta_rule_docs, true(Names == [goal_reached, false_claim, unreachable_goal, give_up, escape_done,
                                    subgoal_reached, subgoal_blocked, final_approach,
                                    surrounded, evade, give_up_waiting, wait_for_mover,
                                    cleared, plan_ahead, oscillation, stuck, slow_progress,
                                    detour_done, shield,
                                    world_goal_reached])) :-
    findall(N, meta_rule_doc(N, _), Names),
    forall(meta_rule_doc(_, Text), assertion(atom(Text))).

% Defaults of the options, seen through the behaviour they control.

test(default_escape_kb_none, [cleanup(end_mission(t1))]) :-
    start(t1, []),
    step(t1, not_safe(r1, r3, northeast), 1, [danger_quadrants(4)], C),
    assertion(mode(C, go)),
    assertion(kb(C, goto_ball_500000)),
    assertion(events(C, [])).

test(default_surround_quadrants_3, [cleanup(end_mission(t1))]) :-
    start_escape(t1, []),
    step(t1, not_safe(r1, r3, northeast), 1, [danger_quadrants(2)], C1),
    assertion(mode(C1, go)),
    step(t1, not_safe(r1, r3, northeast), 2, [danger_quadrants(3)], C2),
    assertion(mode(C2, escape)),
    assertion(event_names(C2, [surrounded])).

test(surround_quadrants_option, [cleanup(end_mission(t1))]) :-
    start_escape(t1, [surround_quadrants(2)]),
    step(t1, not_safe(r1, r3, northeast), 1, [danger_quadrants(1)], C1),
    assertion(mode(C1, go)),
    step(t1, not_safe(r1, r3, northeast), 2, [danger_quadrants(2)], C2),
    assertion(mode(C2, escape)).

test(default_stop_patience_15, [cleanup(end_mission(t1))]) :-
    start_escape(t1, []),
    steps(t1, 1, 14, moving_collision, C14),
    assertion(mode(C14, wait)),
    step(t1, collision(r1, r3, northeast), 15, [closest(moving), approaching(false)], C15),
    assertion(event_names(C15, [give_up_waiting])),
    assertion(mode(C15, escape)).

test(default_oscillation_window_24, [cleanup(end_mission(t1))]) :-
    start(t1, []),
    steps(t1, 1, 23, oscillating(northeast), C23),
    assertion(mode(C23, go)),
    mission_log(t1, Log),
    assertion(Log == []),
    step(t1, safe(northeast), 24, [progress(false)], C24),
    assertion(event_names(C24, [oscillation])),
    assertion(mode(C24, detour(left, 39))).         % detour_ticks 40, one used

test(default_stuck_72, [cleanup(end_mission(t1))]) :-
    % stuck: three default oscillation windows
    start(t1, []),
    forall(between(1, 71, T),
           ( step(t1, not_safe(r1, r3, northeast), T, [progress(false)], C),
             assertion(C = command(east, false, goto_ball_500000, rule_3, _, go, []))
           )),
    step(t1, not_safe(r1, r3, northeast), 72, [progress(false)], C72),
    assertion(C72 = command(east, false, goto_ball_500000, detour, _, detour(left, 39),
                            [event(stuck, 'goto_ball_500000 -> detour(left)')])).

test(default_detour_ticks_40, [cleanup(end_mission(t1))]) :-
    start(t1, []),
    steps(t1, 1, 24, oscillating(northeast), C24),
    assertion(mode(C24, detour(left, 39))),
    steps(t1, 25, 63, oscillating(northeast), C63),
    assertion(mode(C63, detour(left, 0))),
    assertion(events(C63, [])),
    step(t1, not_safe(r1, r3, northeast), 64, [progress(false)], C64),
    assertion(event_names(C64, [detour_done])),
    assertion(mode(C64, go)).

:- end_tests(cognitive_start).


                 /*******************************
                 *         GOAL REACHED         *
                 *******************************/

:- begin_tests(cognitive_goal_reached,
               [ setup(unit_setup), cleanup(unit_cleanup) ]).

test(ordinary_tick, [setup(start(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, safe(southwest), 1, [], C),
    C = command(Action, Advance, KB, Rule, CF, Mode, Events),
    assertion(Action-Advance-KB-Rule-Mode-Events ==
              southwest-false-goto_ball_500000-rule_17-go-[]),
    assertion(approx(CF, 0.5078)).

test(not_safe_tick, [setup(start(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, not_safe(r1, r3, north), 1, [], C),
    C = command(Action, Advance, KB, Rule, CF, Mode, Events),
    assertion(Action-Advance-KB-Rule-Mode-Events ==
              east-false-goto_ball_500000-rule_3-go-[]),
    assertion(approx(CF, 0.7384)).

test(advance, [setup(start_mission(t1, [goal(ball, goto_ball_500000),
                                        goal(post, goto_ball_500000)], [])),
               cleanup(end_mission(t1))]) :-
    step(t1, safe(east), 1, [], _),
    step(t1, victory, 2, [], C),
    C = command(Action, Advance, KB, Rule, CF, Mode, Events),
    assertion(Action == stop),
    assertion(Advance == true),
    assertion(KB-Rule == goto_ball_500000-rule_18),
    assertion(approx(CF, 1.0)),
    assertion(Mode == go),
    assertion(Events = [event(goal_reached, _)]),
    Events = [event(_, What)],
    assertion(sub_atom(What, _, _, _, ball)),
    assertion(sub_atom(What, _, _, _, post)),
    mission_log(t1, Log),
    assertion(Log == [event(2, goal_reached, What)]),
    mission_state(t1, State),
    assertion(State == state(go, [goal(post, goto_ball_500000)])).

test(advance_uses_next_goal_kb, [cleanup(end_mission(t1))]) :-
    % the second goal is pursued with its own KB
    start_mission(t1, [goal(ball, goto_ball_500000), goal(out, escape_500000)], []),
    step(t1, victory, 1, [], C1),
    assertion(advance(C1, true)),
    step(t1, not_safe(r1, r1, north), 2, [], C2),
    assertion(kb(C2, escape_500000)),
    assertion(action(C2, west)),
    assertion(rule(C2, rule_1)).

test(last_goal_done, [setup(start(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, victory, 1, [], C),
    C = command(Action, Advance, _, _, _, Mode, Events),
    assertion(Action-Advance-Mode == stop-true-done),
    assertion(Events = [event(goal_reached, _)]),
    Events = [event(_, What)],
    assertion(sub_atom(What, _, _, _, 'mission complete')),
    mission_state(t1, State),
    assertion(State == state(done, [])).

test(after_done, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, victory, 1, [], _),
    mission_log(t1, Log1),
    forall(member(T-Spec-Over,
                  [ 2-safe(east)-[],
                    3-victory-[],
                    4-not_safe(r1, r3, east)-[danger_quadrants(4)],
                    5-collision(r1, r3, east)-[closest(static)]
                  ]),
           ( step(t1, Spec, T, Over, C),
             assertion(C == command(stop, false, none, none, 0.0, done, []))
           )),
    mission_log(t1, Log5),
    assertion(Log5 == Log1),
    assertion(mission_mode(t1, done)).

test(mission_state_det_when_done,
     [ setup(start(t1, [])), cleanup(end_mission(t1))
     ]) :-
    step(t1, victory, 1, [], _),
    findall(S, mission_state(t1, S), States),
    assertion(States == [state(done, [])]),
    call_cleanup(mission_state(t1, _), Det = true),
    assertion(Det == true).

test(three_goals, [cleanup(end_mission(t1))]) :-
    three_goals(Goals),
    start_mission(t1, Goals, []),
    step(t1, safe(east), 1, [], _),
    step(t1, not_safe(r1, r3, east), 2, [progress(false)], _),
    step(t1, victory, 3, [], C3),
    assertion(advance(C3, true)), assertion(mode(C3, go)),
    assertion(mission_goals(t1, [goal(post, _), goal(home, _)])),
    step(t1, safe(north), 4, [], C4),
    assertion(advance(C4, false)), assertion(action(C4, north)),
    step(t1, victory, 5, [], C5),
    assertion(advance(C5, true)), assertion(mode(C5, go)),
    assertion(mission_goals(t1, [goal(home, _)])),
    step(t1, safe(west), 6, [], _),
    step(t1, safe(west), 7, [], _),
    step(t1, victory, 8, [], C8),
    assertion(advance(C8, true)), assertion(mode(C8, done)),
    assertion(mission_goals(t1, [])),
    step(t1, victory, 9, [], C9),
    assertion(C9 == command(stop, false, none, none, 0.0, done, [])),
    mission_log(t1, Log),
    assertion(Log = [ event(3, goal_reached, _),
                      event(5, goal_reached, _),
                      event(8, goal_reached, _)
                    ]),
    Log = [event(_, _, W1), event(_, _, W2), event(_, _, W3)],
    assertion(sub_atom(W1, _, _, _, 'reached ball')),
    assertion(sub_atom(W1, _, _, _, 'next goal post')),
    assertion(sub_atom(W2, _, _, _, 'reached post')),
    assertion(sub_atom(W2, _, _, _, 'next goal home')),
    assertion(sub_atom(W3, _, _, _, 'reached home')),
    assertion(sub_atom(W3, _, _, _, 'mission complete')).

test(goal_reached_while_waiting, [setup(start(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, collision(r1, r3, east), 1, [closest(moving), approaching(false)], C1),
    assertion(mode(C1, wait)),
    step(t1, victory, 2, [], C2),
    assertion(advance(C2, true)),
    assertion(event_names(C2, [goal_reached])),
    assertion(mode(C2, done)).

test(false_claim_holds_and_keeps_the_goal,
     [setup(start_mission(t1, [goal(ball, escape_500000)], [])), cleanup(end_mission(t1))]) :-
    % the escape KB concludes success in the safe zone: for a ball, a claim the percept refutes
    step(t1, safe(east), 1, [], C),
    C = command(Action, Advance, _, _, _, Mode, Events),
    assertion(Action-Advance-Mode == stop-false-go),
    assertion(Events = [event(false_claim, _)]),
    Events = [event(_, What)],
    assertion(sub_atom(What, _, _, _, 'success in the safe zone')),
    mission_state(t1, state(go, Goals)),
    assertion(Goals == [goal(ball, escape_500000)]).

test(success_in_the_victory_zone_is_no_false_claim, [setup(start(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, victory, 1, [], C),
    C = command(_, Advance, _, _, _, _, Events),
    assertion(Advance == true),
    assertion(\+ memberchk(event(false_claim, _), Events)).

:- end_tests(cognitive_goal_reached).


                 /*******************************
                 *      SURROUNDED / ESCAPE     *
                 *******************************/

:- begin_tests(cognitive_surrounded, [setup(unit_setup), cleanup(unit_cleanup)]).

test(surrounded, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    % the goal KB would say east (rule_3); the escape KB answers the
    % escape percept r2/r3 with north (rule_7)
    step(t1, not_safe(r1, r3, northeast), 1, [danger_quadrants(3)], C),
    C = command(Action, Advance, KB, Rule, CF, Mode, Events),
    assertion(Action-Advance-KB-Rule-Mode == north-false-escape_500000-rule_7-escape),
    assertion(approx(CF, 0.7703)),
    assertion(Events == [event(surrounded, 'goto_ball_500000 -> escape_500000')]),
    mission_log(t1, Log),
    assertion(Log == [event(1, surrounded, 'goto_ball_500000 -> escape_500000')]).

test(escape_follows_escape_percept, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, not_safe(r1, r3, northeast), 1, [danger_quadrants(3)], _),
    escape_percept(not_safe(r1, r1, south), E2),
    step(t1, not_safe(r1, r3, northeast), 2, [danger_quadrants(3), E2], C2),
    assertion(C2 = command(west, false, escape_500000, rule_1, _, escape, [])),
    escape_percept(not_safe(r2, r3, south), E3),
    step(t1, safe(northeast), 3, [danger_quadrants(1), E3], C3),
    assertion(C3 = command(north, false, escape_500000, rule_7, _, escape, [])).

test(escape_done, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, not_safe(r1, r3, northeast), 1, [danger_quadrants(3)], _),
    escape_percept(safe(south), Safe),
    step(t1, safe(northwest), 2, [danger_quadrants(0), Safe], C),
    C = command(Action, Advance, KB, Rule, CF, Mode, Events),
    % back to the goal KB in the same tick: its safe rule, not the
    % escape KB's success
    assertion(Action-Advance-KB-Rule-Mode == northwest-false-goto_ball_500000-rule_17-go),
    assertion(approx(CF, 0.5078)),
    assertion(Events == [event(escape_done, 'escape_500000 -> goto_ball_500000')]),
    mission_log(t1, Log),
    assertion(Log = [event(1, surrounded, _), event(2, escape_done, _)]),
    assertion(mission_mode(t1, go)).

test(escape_done_then_goal_kb_not_safe, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, not_safe(r1, r3, northeast), 1, [danger_quadrants(3)], _),
    escape_percept(safe(south), Safe),
    step(t1, not_safe(r1, r3, northeast), 2, [danger_quadrants(1), Safe], C),
    assertion(C = command(east, false, goto_ball_500000, rule_3, _, go,
                          [event(escape_done, _)])).

test(no_escape_kb, [setup(start(t1, [])), cleanup(end_mission(t1))]) :-
    forall(member(N, [3, 4]),
           ( step(t1, not_safe(r1, r3, northeast), N, [danger_quadrants(N)], C),
             assertion(C = command(east, false, goto_ball_500000, rule_3, _, go, []))
           )),
    mission_log(t1, Log),
    assertion(Log == []).

test(escape_kb_none_option, [setup(start(t1, [escape_kb(none)])), cleanup(end_mission(t1))]) :-
    step(t1, not_safe(r1, r3, northeast), 1, [danger_quadrants(4)], C),
    assertion(mode(C, go)),
    assertion(events(C, [])).

test(once_per_tick, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    % escaping, the escape percept is safe but the situation still says
    % surrounded: escape_done, then surrounded; escape_done may not fire
    % a second time in this tick, so the robot stays in escape mode
    step(t1, not_safe(r1, r3, northeast), 1, [danger_quadrants(3)], _),
    escape_percept(safe(south), Safe),
    step(t1, not_safe(r1, r3, northeast), 2, [danger_quadrants(3), Safe], C),
    assertion(event_names(C, [escape_done, surrounded])),
    assertion(mode(C, escape)),
    assertion(kb(C, escape_500000)),
    assertion(action(C, stop)),
    mission_log(t1, Log),
    assertion(Log = [event(1, surrounded, _), event(2, escape_done, _),
                     event(2, surrounded, _)]).

:- end_tests(cognitive_surrounded).


                 /*******************************
                 *            EVADE             *
                 *******************************/

:- begin_tests(cognitive_evade, [setup(unit_setup), cleanup(unit_cleanup)]).

test(evade_static,
     [ setup(start_escape(t1, [])), cleanup(end_mission(t1)),
       forall(member(Approaching, [true, false]))
     ]) :-
    step(t1, collision(r1, r3, northeast), 1,
         [closest(static), approaching(Approaching)], C),
    C = command(Action, Advance, KB, Rule, CF, Mode, Events),
    assertion(Action-Advance-KB-Rule-Mode == north-false-escape_500000-rule_7-escape),
    assertion(approx(CF, 0.7703)),
    assertion(Events == [event(evade, 'goto_ball_500000 -> escape_500000')]).

test(evade_approaching, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, collision(r1, r3, northeast), 1, [closest(moving), approaching(true)], C),
    assertion(C = command(north, false, escape_500000, rule_7, _, escape,
                          [event(evade, _)])).

test(evade_collision_escape_percept,
     [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    % the escape percept is itself in the collision band: the escape
    % KB's not_safe rule for that state answers, not its collision rule
    escape_percept(collision(r2, r3, south), E1),
    step(t1, collision(r1, r3, northeast), 1, [closest(static), E1], C1),
    assertion(C1 = command(north, false, escape_500000, rule_7, _, escape, [_])),
    escape_percept(collision(r1, r1, south), E2),
    step(t1, collision(r1, r3, northeast), 2, [closest(static), E2], C2),
    C2 = command(Action, _, KB, Rule, CF, Mode, Events),
    assertion(Action-KB-Rule-Mode-Events == west-escape_500000-rule_1-escape-[]),
    assertion(approx(CF, 0.6544)).

test(evade_then_escape_done, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, collision(r1, r3, northeast), 1, [closest(static)], C1),
    assertion(mode(C1, escape)),
    escape_percept(safe(south), Safe),
    step(t1, safe(east), 2, [Safe], C2),
    assertion(C2 = command(east, false, goto_ball_500000, rule_17, _, go,
                           [event(escape_done, _)])).

test(no_escape_kb_waits, [setup(start(t1, [])), cleanup(end_mission(t1))]) :-
    % without an escape KB, the obstacle that evade would escape is waited for
    step(t1, collision(r1, r3, northeast), 1, [closest(static), approaching(true)], C),
    assertion(C = command(stop, false, goto_ball_500000, rule_19, _, wait,
                          [event(wait_for_mover, _)])).

test(no_evade_out_of_collision, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, not_safe(r1, r3, northeast), 1, [closest(static), approaching(true)], C),
    assertion(C = command(east, false, goto_ball_500000, rule_3, _, go, [])).

:- end_tests(cognitive_evade).


                 /*******************************
                 *            WAITING           *
                 *******************************/

:- begin_tests(cognitive_wait, [setup(unit_setup), cleanup(unit_cleanup)]).

test(wait_for_mover, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, collision(r1, r3, northeast), 1, [closest(moving), approaching(false)], C),
    C = command(Action, Advance, KB, Rule, CF, Mode, Events),
    assertion(Action-Advance-KB-Rule-Mode == stop-false-goto_ball_500000-rule_19-wait),
    assertion(approx(CF, 1.0)),
    assertion(Events == [event(wait_for_mover, 'goto_ball_500000 -> wait')]).

test(keep_waiting, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    steps(t1, 1, 5, moving_collision, C),
    assertion(C = command(stop, false, goto_ball_500000, rule_19, _, wait, [])),
    mission_log(t1, Log),
    assertion(Log = [event(1, wait_for_mover, _)]).

test(cleared,
     [ setup(start_escape(t1, [])), cleanup(end_mission(t1)),
       forall(member(Spec-Action-Rule, [ safe(southeast)-southeast-rule_17,
                                         not_safe(r1, r3, north)-east-rule_3 ]))
     ]) :-
    steps(t1, 1, 3, moving_collision, _),
    step(t1, Spec, 4, [closest(moving), approaching(false)], C),
    C = command(A, Advance, KB, R, _, Mode, Events),
    assertion(A-Advance-KB-R-Mode == Action-false-goto_ball_500000-Rule-go),
    assertion(Events == [event(cleared, 'wait -> goto_ball_500000')]).

test(give_up_waiting, [setup(start_escape(t1, [stop_patience(3)])), cleanup(end_mission(t1))]) :-
    steps(t1, 1, 2, moving_collision, C2),
    assertion(mode(C2, wait)),
    step(t1, collision(r1, r3, northeast), 3, [closest(moving), approaching(false)], C3),
    C3 = command(Action, _, KB, Rule, _, Mode, Events),
    % the escape KB answers the escape percept (r2/r3: north)
    assertion(Action-KB-Rule-Mode == north-escape_500000-rule_7-escape),
    assertion(Events == [event(give_up_waiting, 'goto_ball_500000 -> escape_500000')]),
    mission_log(t1, Log),
    assertion(Log = [event(1, wait_for_mover, _), event(3, give_up_waiting, _)]).

test(patience_counts_consecutive_collision_ticks,
     [setup(start_escape(t1, [stop_patience(3)])), cleanup(end_mission(t1))]) :-
    steps(t1, 1, 2, moving_collision, _),
    step(t1, safe(east), 3, [], C3),                % cleared: the count restarts
    assertion(event_names(C3, [cleared])),
    steps(t1, 4, 5, moving_collision, C5),
    assertion(mode(C5, wait)),
    step(t1, collision(r1, r3, northeast), 6, [closest(moving), approaching(false)], C6),
    assertion(event_names(C6, [give_up_waiting])).

test(no_escape_kb_waits_on, [setup(start(t1, [stop_patience(3)])), cleanup(end_mission(t1))]) :-
    steps(t1, 1, 20, moving_collision, C),
    assertion(C = command(stop, false, goto_ball_500000, rule_19, _, wait, [])),
    mission_log(t1, Log),
    assertion(Log = [event(1, wait_for_mover, _)]).

test(waiting_mover_turns_towards_us, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    steps(t1, 1, 2, moving_collision, _),
    step(t1, collision(r1, r3, northeast), 3, [closest(moving), approaching(true)], C),
    assertion(C = command(north, false, escape_500000, rule_7, _, escape,
                          [event(evade, _)])).

:- end_tests(cognitive_wait).


                 /*******************************
                 *       OSCILLATION, DETOUR    *
                 *******************************/

:- begin_tests(cognitive_detour, [setup(unit_setup), cleanup(unit_cleanup)]).

%   With these options the oscillation window W is 4 ticks, so `stuck`
%   fires after 3 x 4 = 12 ticks without progress; a detour lasts at
%   most 3 ticks.

detour_options([oscillation_window(4), detour_ticks(3)]).

start_detour(Agent) :-
    detour_options(Options),
    start(Agent, Options).

start_detour_escape(Agent) :-
    detour_options(Options),
    start_escape(Agent, Options).

%   oscillate(+Agent, +GD, -Command): ticks 1-4 oscillate, with the goal
%   in direction GD and the obstacle to the north.

oscillate(Agent, GD, C4) :-
    steps(Agent, 1, 4, oscillating(GD), C4).

%   Inputs for steps/5 and quiet/5: no progress, the obstacle (default)
%   to the north of a goal to the northeast, and the zone never changes.

flat(_, not_safe(r1, r3, northeast), [progress(false)]).        % east, rule_3
flat_safe(_, safe(northeast), [progress(false)]).               % northeast, rule_17
flat_blind(_, blind(not_safe, northeast), [progress(false)]).   % stop, no_rule
flat_escaping(_, not_safe(r1, r3, northeast), [progress(false)]).  % escape percept r2/r3

%   A pushy goal KB: goto_ball_500000, except that in the collision zone
%   it heads for the target instead of saying stop, so that no collision
%   meta-rule takes over and detour_done sees the collision zone.

pushy_kb(pushy_goto_ball).

load_pushy_kb :-
    pushy_kb(Name),
    tmp_file_stream(File, Out, [extension(pl)]),
    forall(kb_meta(goto_ball_500000, K, V), portray_clause(Out, kb_meta(K, V))),
    forall(kb_rule(goto_ball_500000, Id, Conds0, Concl0, CF),
           (   Conds0 = [robot(zone, collision)]
           ->  portray_clause(Out, rule(Id, [robot(zone, collision), target(direction, X)],
                                        robot(action, X), CF))
           ;   portray_clause(Out, rule(Id, Conds0, Concl0, CF))
           )),
    close(Out),
    load_kb(File, Name),
    delete_file(File).

start_pushy_detour(Agent) :-
    load_pushy_kb,
    pushy_kb(KB),
    detour_options(Options),
    start_mission(Agent, [goal(ball, KB)], Options).

end_pushy_detour(Agent) :-
    end_mission(Agent),
    pushy_kb(KB),
    unload_kb(KB).

test(oscillation_left, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % goal northeast, obstacle north: going east (obstacle on the left,
    % clockwise 90 degrees) is closer to the goal than going west
    steps(t1, 1, 3, oscillating(northeast), C3),
    assertion(C3 = command(_, false, goto_ball_500000, rule_17, _, go, [])),
    step(t1, not_safe(r1, r3, northeast), 4, [progress(false), obstacle(direction, north)], C),
    C = command(Action, Advance, KB, Rule, CF, Mode, Events),
    assertion(Action-Advance-KB-Rule-Mode == east-false-goto_ball_500000-detour-detour(left, 2)),
    assertion(approx(CF, 0.7384)),                  % the goal KB's decision (rule_3)
    assertion(Events == [event(oscillation, 'goto_ball_500000 -> detour(left)')]).

test(oscillation_right, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % goal northwest, obstacle north: counter-clockwise, west
    oscillate(t1, northwest, C),
    assertion(C = command(west, false, goto_ball_500000, detour, _, detour(right, 2),
                          [event(oscillation, 'goto_ball_500000 -> detour(right)')])).

test(oscillation_sides,
     [ setup(start_detour(t1)), cleanup(end_mission(t1)),
       forall(member(OD-GD-Side-Action,
                     [ east-south-left-south,        % tangents south (gap 0), north (gap 4)
                       east-north-right-north,
                       south-west-left-west,
                       south-east-right-east,
                       west-southwest-right-south,   % north is 3 away, south 1
                       north-north-left-east         % east and west 2 away: a tie, left
                     ]))
     ]) :-
    % tick 4 is not_safe and the obstacle is at most 90 degrees from the
    % goal: the path is not clear, the detour goes on
    numlist(1, 4, Ts),
    foldl([T, _, C]>>( (   T mod 2 =:= 1
                       ->  Spec = safe(GD)
                       ;   Spec = not_safe(r1, r3, GD)
                       ),
                       step(t1, Spec, T, [progress(false), obstacle(direction, OD)], C)
                     ),
          Ts, none, C4),
    format(atom(What), 'goto_ball_500000 -> ~w', [detour(Side)]),
    assertion(C4 = command(Action, false, goto_ball_500000, detour, _, detour(Side, 2),
                           [event(oscillation, What)])).

test(detour_clear_at_once, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % goal south, obstacle north (180 degrees): the oscillation starts a
    % detour, and the path is clear already, so the detour ends in the
    % same tick and the goal KB moves; the watch starts afresh
    steps(t1, 1, 3, oscillating(south), _),
    Expected = command(east, false, goto_ball_500000, rule_3, _, go,
                       [ event(oscillation, 'goto_ball_500000 -> detour(left)'),
                         event(detour_done, 'detour(left) -> goto_ball_500000')
                       ]),
    step(t1, not_safe(r1, r3, south), 4, [progress(false), obstacle(direction, north)], C4),
    assertion(C4 = Expected),
    steps(t1, 5, 7, oscillating(south), C7),
    assertion(C7 = command(south, false, goto_ball_500000, rule_17, _, go, [])),
    step(t1, not_safe(r1, r3, south), 8, [progress(false), obstacle(direction, north)], C8),
    assertion(C8 = Expected),
    mission_log(t1, Log),
    assertion(Log = [event(4, oscillation, _), event(4, detour_done, _),
                     event(8, oscillation, _), event(8, detour_done, _)]).

test(no_oscillation_without_flips, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % no progress, but the zone never changes (stuck comes at tick 12)
    quiet(t1, 1, 11, flat, command(east, false, goto_ball_500000, rule_3, _, go, [])).

test(no_oscillation_one_flip, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    forall(member(T-Spec-Action-Rule,
                  [ 1-safe(northeast)-northeast-rule_17,
                    2-safe(northeast)-northeast-rule_17,
                    3-not_safe(r1, r3, northeast)-east-rule_3,
                    4-not_safe(r1, r3, northeast)-east-rule_3,
                    5-not_safe(r1, r3, northeast)-east-rule_3
                  ]),
           ( step(t1, Spec, T, [progress(false)], C),
             assertion(C = command(Action, false, goto_ball_500000, Rule, _, go, []))
           )).

test(no_oscillation_with_progress, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    forall(between(1, 16, T),
           ( oscillating(northeast, T, Spec, _),
             step(t1, Spec, T, [progress(true)], C),
             assertion(mode(C, go)),
             assertion(events(C, []))
           )).

test(progress_restarts_the_window, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    steps(t1, 1, 3, oscillating(northeast), _),
    step(t1, not_safe(r1, r3, northeast), 4, [progress(true)], C4),
    assertion(C4 = command(east, false, goto_ball_500000, rule_3, _, go, [])),
    steps(t1, 5, 7, oscillating(northeast), C7),
    assertion(C7 = command(northeast, false, goto_ball_500000, rule_17, _, go, [])),
    step(t1, not_safe(r1, r3, northeast), 8, [progress(false)], C8),
    assertion(event_names(C8, [oscillation])).

test(flips_through_collision, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % the collision zone counts for the flips too: not_safe -> collision
    % -> not_safe is two flips
    forall(member(T-Spec, [1-not_safe(r1, r3, northeast), 2-not_safe(r1, r3, northeast),
                           3-collision(r1, r3, northeast)]),
           step(t1, Spec, T, [progress(false), closest(moving), approaching(false)], _)),
    step(t1, not_safe(r1, r3, northeast), 4, [progress(false)], C4),
    % waiting was cleared (not collision any more), then the oscillation
    assertion(C4 = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                           [ event(cleared, 'wait -> goto_ball_500000'),
                             event(oscillation, 'goto_ball_500000 -> detour(left)')
                           ])).

test(flips_safe_collision_safe, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % safe -> collision -> safe is two flips, without the not_safe zone
    step(t1, safe(northeast), 1, [progress(false)], C1),
    assertion(C1 = command(northeast, false, goto_ball_500000, rule_17, _, go, [])),
    step(t1, safe(northeast), 2, [progress(false)], _),
    step(t1, collision(r1, r3, northeast), 3, [progress(false)], C3),
    assertion(C3 = command(stop, false, goto_ball_500000, rule_19, _, wait,
                           [event(wait_for_mover, 'goto_ball_500000 -> wait')])),
    step(t1, safe(northeast), 4, [progress(false)], C4),
    assertion(C4 = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                           [ event(cleared, 'wait -> goto_ball_500000'),
                             event(oscillation, 'goto_ball_500000 -> detour(left)')
                           ])).

test(one_flip_through_collision, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % collision -> not_safe is one flip: no oscillation, however long
    % the robot makes no progress; stuck after 12 ticks
    step(t1, collision(r1, r3, northeast), 1, [progress(false)], C1),
    assertion(C1 = command(stop, false, goto_ball_500000, rule_19, _, wait,
                           [event(wait_for_mover, _)])),
    step(t1, collision(r1, r3, northeast), 2, [progress(false)], C2),
    assertion(C2 = command(stop, false, goto_ball_500000, rule_19, _, wait, [])),
    step(t1, not_safe(r1, r3, northeast), 3, [progress(false)], C3),
    assertion(C3 = command(east, false, goto_ball_500000, rule_3, _, go,
                           [event(cleared, 'wait -> goto_ball_500000')])),
    quiet(t1, 4, 11, flat, command(east, false, goto_ball_500000, rule_3, _, go, [])),
    step(t1, not_safe(r1, r3, northeast), 12, [progress(false)], C12),
    assertion(C12 = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                            [event(stuck, 'goto_ball_500000 -> detour(left)')])).

test(switch_keeps_flat_ticks, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % go -> wait_for_mover -> cleared, all in the not_safe zone: neither
    % switch restarts the count of ticks without progress, so stuck
    % fires at tick 12, three ticks after cleared
    quiet(t1, 1, 5, flat, command(east, false, goto_ball_500000, rule_3, _, go, [])),
    step(t1, blind(not_safe, northeast), 6, [progress(false)], C6),
    assertion(C6 = command(stop, false, goto_ball_500000, no_rule, _, wait,
                           [event(wait_for_mover, 'goto_ball_500000 -> wait')])),
    quiet(t1, 7, 8, flat_blind,
          command(stop, false, goto_ball_500000, no_rule, _, wait, [])),
    step(t1, not_safe(r1, r3, northeast), 9, [progress(false)], C9),
    assertion(C9 = command(east, false, goto_ball_500000, rule_3, _, go,
                           [event(cleared, 'wait -> goto_ball_500000')])),
    quiet(t1, 10, 11, flat, command(east, false, goto_ball_500000, rule_3, _, go, [])),
    step(t1, not_safe(r1, r3, northeast), 12, [progress(false)], C12),
    assertion(C12 = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                            [event(stuck, 'goto_ball_500000 -> detour(left)')])),
    mission_log(t1, Log),
    assertion(Log = [event(6, wait_for_mover, _), event(9, cleared, _),
                     event(12, stuck, _)]).

test(escape_keeps_the_watch, [setup(start_detour_escape(t1)), cleanup(end_mission(t1))]) :-
    % surrounded -> escape: the zone flips and the ticks without progress
    % of the escape count; the watch covers escape too, so after 3 x W
    % ticks without progress stuck fires in escape mode (a detour: the
    % first answer to a stall)
    step(t1, not_safe(r1, r3, northeast), 1, [progress(false), danger_quadrants(3)], C1),
    assertion(C1 = command(north, false, escape_500000, rule_7, _, escape,
                           [event(surrounded, 'goto_ball_500000 -> escape_500000')])),
    forall(between(2, 11, T),
           ( oscillating(northeast, T, Spec, Over),
             step(t1, Spec, T, Over, C),
             assertion(C = command(north, false, escape_500000, rule_7, _, escape, []))
           )),
    oscillating(northeast, 12, Spec12, Over12),
    step(t1, Spec12, 12, Over12, C12),
    assertion(C12 = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                            [event(stuck, _)])),
    mission_mode(t1, Mode),
    assertion(Mode == detour(left, 2)).

test(escape_keeps_flat_ticks, [setup(start_detour_escape(t1)), cleanup(end_mission(t1))]) :-
    % as above, but the zone never changes: stuck in escape mode all the same
    step(t1, not_safe(r1, r3, northeast), 1, [progress(false), danger_quadrants(3)], C1),
    assertion(C1 = command(north, false, escape_500000, rule_7, _, escape, [event(surrounded, _)])),
    quiet(t1, 2, 11, flat_escaping,
          command(north, false, escape_500000, rule_7, _, escape, [])),
    step(t1, not_safe(r1, r3, northeast), 12, [progress(false)], C12),
    assertion(C12 = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                            [event(stuck, 'escape_500000 -> detour(left)')])).

test(stuck, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % 3 x W ticks without progress and without flips: a detour, the side
    % chosen as for the oscillation
    quiet(t1, 1, 11, flat, command(east, false, goto_ball_500000, rule_3, _, go, [])),
    mission_log(t1, Log11),
    assertion(Log11 == []),
    step(t1, not_safe(r1, r3, northeast), 12, [progress(false)], C),
    C = command(Action, Advance, KB, Rule, CF, Mode, Events),
    assertion(Action-Advance-KB-Rule-Mode == east-false-goto_ball_500000-detour-detour(left, 2)),
    assertion(approx(CF, 0.7384)),                  % the goal KB's decision (rule_3)
    assertion(Events == [event(stuck, 'goto_ball_500000 -> detour(left)')]),
    mission_log(t1, Log),
    assertion(Log == [event(12, stuck, 'goto_ball_500000 -> detour(left)')]).

test(stuck_in_the_safe_zone, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    quiet(t1, 1, 11, flat_safe,
          command(northeast, false, goto_ball_500000, rule_17, _, go, [])),
    step(t1, safe(northeast), 12, [progress(false)], C),
    assertion(C = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                          [event(stuck, 'goto_ball_500000 -> detour(left)')])).

test(stuck_one_flip, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % one flip is no oscillation, but stuck does not care about the zones
    quiet(t1, 1, 5, flat_safe,
          command(northeast, false, goto_ball_500000, rule_17, _, go, [])),
    quiet(t1, 6, 11, flat, command(east, false, goto_ball_500000, rule_3, _, go, [])),
    step(t1, not_safe(r1, r3, northeast), 12, [progress(false)], C),
    assertion(C = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                          [event(stuck, 'goto_ball_500000 -> detour(left)')])).

test(stuck_sides,
     [ setup(start_detour(t1)), cleanup(end_mission(t1)),
       forall(member(OD-GD-Side-Action,
                     [ north-northeast-left-east,
                       north-northwest-right-west,
                       west-southwest-right-south,
                       east-south-left-south,
                       north-north-left-east          % a tie: left
                     ]))
     ]) :-
    forall(between(1, 11, T),
           ( step(t1, not_safe(r1, r3, GD), T, [progress(false), obstacle(direction, OD)], C),
             assertion(C = command(east, false, goto_ball_500000, rule_3, _, go, []))
           )),
    step(t1, not_safe(r1, r3, GD), 12, [progress(false), obstacle(direction, OD)], C12),
    format(atom(What), 'goto_ball_500000 -> ~w', [detour(Side)]),
    assertion(C12 = command(Action, false, goto_ball_500000, detour, _, detour(Side, 2),
                            [event(stuck, What)])).

test(progress_restarts_stuck, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    quiet(t1, 1, 8, flat, command(east, false, goto_ball_500000, rule_3, _, go, [])),
    step(t1, not_safe(r1, r3, northeast), 9, [progress(true)], C9),
    assertion(C9 = command(east, false, goto_ball_500000, rule_3, _, go, [])),
    quiet(t1, 10, 20, flat, command(east, false, goto_ball_500000, rule_3, _, go, [])),
    step(t1, not_safe(r1, r3, northeast), 21, [progress(false)], C21),
    assertion(C21 = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                            [event(stuck, 'goto_ball_500000 -> detour(left)')])).

test(detour_done_restarts_stuck, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % a detour that ends on a clear path restarts the count, and records
    % no failed side
    steps(t1, 1, 12, flat, C12),
    assertion(event_names(C12, [stuck])),
    step(t1, not_safe(r1, r3, northeast), 13, [progress(false), obstacle(direction, south)], C13),
    assertion(C13 = command(east, false, goto_ball_500000, rule_3, _, go,
                            [event(detour_done, 'detour(left) -> goto_ball_500000')])),
    quiet(t1, 14, 24, flat, command(east, false, goto_ball_500000, rule_3, _, go, [])),
    step(t1, not_safe(r1, r3, northeast), 25, [progress(false)], C25),
    assertion(C25 = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                            [event(stuck, 'goto_ball_500000 -> detour(left)')])),
    mission_log(t1, Log),
    assertion(Log = [event(12, stuck, _), event(13, detour_done, _), event(25, stuck, _)]).

test(stuck_used_up_other_side, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % a stuck detour used up: the count restarts, and the next stuck
    % detour goes round the other side
    steps(t1, 1, 12, flat, C12),
    assertion(mode(C12, detour(left, 2))),
    step(t1, not_safe(r1, r3, northeast), 13, [progress(false)], C13),
    assertion(C13 = command(east, false, goto_ball_500000, detour, _, detour(left, 1), [])),
    step(t1, not_safe(r1, r3, northeast), 14, [progress(false)], C14),
    assertion(C14 = command(east, false, goto_ball_500000, detour, _, detour(left, 0), [])),
    step(t1, not_safe(r1, r3, northeast), 15, [progress(false)], C15),
    assertion(C15 = command(east, false, goto_ball_500000, rule_3, _, go,
                            [event(detour_done, 'detour(left) -> goto_ball_500000')])),
    quiet(t1, 16, 26, flat, command(east, false, goto_ball_500000, rule_3, _, go, [])),
    step(t1, not_safe(r1, r3, northeast), 27, [progress(false)], C27),
    assertion(C27 = command(west, false, goto_ball_500000, detour, _, detour(right, 2),
                            [event(stuck, 'goto_ball_500000 -> detour(right)')])).

test(stuck_while_waiting, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % the watch covers waiting too: waiting 3 x W ticks without progress
    % is stuck, and the answer is a detour; as the KB still says stop
    % for the (moving) obstacle, the detour waits in the same tick
    step(t1, blind(not_safe, northeast), 1, [progress(false)], C1),
    assertion(C1 = command(stop, false, goto_ball_500000, no_rule, _, wait,
                           [event(wait_for_mover, _)])),
    quiet(t1, 2, 11, flat_blind, command(stop, false, goto_ball_500000, no_rule, _, wait, [])),
    step(t1, blind(not_safe, northeast), 12, [progress(false)], C12),
    assertion(C12 = command(stop, false, goto_ball_500000, no_rule, _, wait,
                            [ event(stuck, 'goto_ball_500000 -> detour(left)'),
                              event(wait_for_mover, 'goto_ball_500000 -> wait')
                            ])),
    mission_log(t1, Log),
    assertion(Log = [event(1, wait_for_mover, _), event(12, stuck, _), event(12, wait_for_mover, _)]).

test(detour_follows_obstacle, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    oscillate(t1, northeast, _),
    % the obstacle is now to the east (45 degrees from the goal): keeping
    % it on the left is south
    step(t1, not_safe(r1, r3, northeast), 5, [progress(false), obstacle(direction, east)], C5),
    assertion(C5 = command(south, false, goto_ball_500000, detour, _, detour(left, 1), [])),
    % northwest (90 degrees, not safe): northeast
    step(t1, not_safe(r1, r3, northeast), 6,
         [progress(false), obstacle(direction, northwest)], C6),
    assertion(C6 = command(northeast, false, goto_ball_500000, detour, _, detour(left, 0), [])).

test(detour_done_clear_not_safe,
     [ setup(start_detour(t1)), cleanup(end_mission(t1)),
       forall(member(OD, [south, southwest, west]))      % 135, 180, 135 degrees from northeast
     ]) :-
    % not safe: the obstacle must be at least 135 degrees from the goal
    oscillate(t1, northeast, _),
    step(t1, not_safe(r1, r3, northeast), 5, [progress(false), obstacle(direction, OD)], C),
    C = command(Action, Advance, KB, Rule, CF, Mode, Events),
    assertion(Action-Advance-KB-Rule-Mode == east-false-goto_ball_500000-rule_3-go),
    assertion(approx(CF, 0.7384)),
    assertion(Events == [event(detour_done, 'detour(left) -> goto_ball_500000')]),
    mission_log(t1, Log),
    assertion(Log = [event(4, oscillation, _), event(5, detour_done, _)]).

test(detour_done_clear_safe,
     [ setup(start_detour(t1)), cleanup(end_mission(t1)),
       forall(member(OD, [southeast, south, southwest, west, northwest]))  % 90 to 180 degrees
     ]) :-
    % safe: 90 degrees is enough
    oscillate(t1, northeast, _),
    step(t1, safe(northeast), 5, [progress(false), obstacle(direction, OD)], C),
    assertion(C = command(northeast, false, goto_ball_500000, rule_17, _, go,
                          [event(detour_done, 'detour(left) -> goto_ball_500000')])).

test(detour_path_not_clear,
     [ setup(start_detour(t1)), cleanup(end_mission(t1)),
       forall(member(Spec-OD-Action,
                     [ safe(northeast)-northeast-southeast,             % 0 degrees
                       safe(northeast)-east-south,                      % 45 degrees
                       safe(northeast)-north-east,                      % 45 degrees
                       not_safe(r1, r3, northeast)-northeast-southeast, % 0 degrees
                       not_safe(r1, r3, northeast)-east-south,          % 45 degrees
                       not_safe(r1, r3, northeast)-southeast-southwest, % 90 degrees, not safe
                       not_safe(r1, r3, northeast)-northwest-northeast  % 90 degrees, not safe
                     ]))
     ]) :-
    oscillate(t1, northeast, _),
    step(t1, Spec, 5, [progress(false), obstacle(direction, OD)], C),
    assertion(C = command(Action, false, goto_ball_500000, detour, _, detour(left, 1), [])).

test(progress_does_not_end_detour,
     [ setup(start_detour(t1)), cleanup(end_mission(t1)),
       forall(member(Spec-Action-Rule, [ safe(northeast)-northeast-rule_17,
                                         not_safe(r1, r3, northeast)-east-rule_3 ]))
     ]) :-
    % closer to the goal than ever, but the obstacle (north) is still in
    % the way: the detour goes on until it is used up
    oscillate(t1, northeast, _),
    step(t1, Spec, 5, [progress(true)], C5),
    assertion(C5 = command(east, false, goto_ball_500000, detour, _, detour(left, 1), [])),
    step(t1, Spec, 6, [progress(true)], C6),
    assertion(C6 = command(east, false, goto_ball_500000, detour, _, detour(left, 0), [])),
    step(t1, Spec, 7, [progress(true)], C7),
    assertion(C7 = command(Action, false, goto_ball_500000, Rule, _, go,
                           [event(detour_done, 'detour(left) -> goto_ball_500000')])),
    mission_log(t1, Log),
    assertion(Log = [event(4, oscillation, _), event(7, detour_done, _)]).

test(detour_collision, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % a collision during a detour is left to the collision meta-rules
    oscillate(t1, northeast, _),
    step(t1, collision(r1, r3, northeast), 5,
         [progress(false), closest(moving), approaching(false)], C),
    assertion(C = command(stop, false, goto_ball_500000, rule_19, _, wait,
                          [event(wait_for_mover, _)])).

test(detour_collision_not_clear,
     [setup(start_pushy_detour(t1)), cleanup(end_pushy_detour(t1))]) :-
    % in the collision zone the path is never clear, even with the
    % obstacle behind the robot; the KB's own move is executed there
    pushy_kb(KB),
    oscillate(t1, northeast, C4),
    assertion(C4 = command(east, false, KB, detour, _, detour(left, 2), [event(oscillation, _)])),
    step(t1, collision(r1, r3, northeast), 5,
         [progress(false), obstacle(direction, southwest)], C5),
    assertion(C5 = command(northeast, false, KB, rule_19, _, detour(left, 2), [])),
    step(t1, not_safe(r1, r3, northeast), 6,
         [progress(false), obstacle(direction, southwest)], C6),
    assertion(C6 = command(east, false, KB, rule_3, _, go, [event(detour_done, _)])).

test(detour_used_up_other_side, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    oscillate(t1, northeast, C4),
    assertion(mode(C4, detour(left, 2))),
    steps(t1, 5, 6, oscillating(northeast), C6),
    assertion(mode(C6, detour(left, 0))),
    step(t1, safe(northeast), 7, [progress(false)], C7),
    assertion(C7 = command(northeast, false, goto_ball_500000, rule_17, _, go,
                           [event(detour_done, 'detour(left) -> goto_ball_500000')])),
    % the watch for oscillation starts afresh
    steps(t1, 8, 10, oscillating(northeast), C10),
    assertion(mode(C10, go)),
    step(t1, safe(northeast), 11, [progress(false)], C11),
    % left failed for this goal: right now, although left is preferred
    assertion(C11 = command(west, false, goto_ball_500000, detour, _, detour(right, 2),
                            [event(oscillation, 'goto_ball_500000 -> detour(right)')])).

test(failed_side_forgotten_for_next_goal, [cleanup(end_mission(t1))]) :-
    detour_options(Options),
    two_goals(Goals),
    start_mission(t1, Goals, Options),
    oscillate(t1, northeast, _),
    steps(t1, 5, 7, oscillating(northeast), C7),
    assertion(event_names(C7, [detour_done])),
    step(t1, victory, 8, [], C8),
    assertion(advance(C8, true)),
    steps(t1, 9, 12, oscillating(northeast), C12),
    assertion(mode(C12, detour(left, 2))).

test(detour_counters_restart, [setup(start_detour(t1)), cleanup(end_mission(t1))]) :-
    % after detour_done the window is counted afresh, even without progress
    oscillate(t1, northeast, _),
    step(t1, safe(northeast), 5, [progress(false), obstacle(direction, south)], C5),
    assertion(event_names(C5, [detour_done])),
    steps(t1, 6, 8, oscillating(northeast), C8),
    assertion(mode(C8, go)),
    step(t1, not_safe(r1, r3, northeast), 9, [progress(false)], C9),
    assertion(event_names(C9, [oscillation])).

:- end_tests(cognitive_detour).


                 /*******************************
                 *          INVARIANTS          *
                 *******************************/

:- begin_tests(cognitive_invariants, [setup(unit_setup), cleanup(unit_cleanup)]).

test(events_logged, [setup(start_escape(t1, [stop_patience(2)])), cleanup(end_mission(t1))]) :-
    % a run through every meta-rule; collect the events of the commands
    Script = [ 1-safe(east)-[],
               2-collision(r1, r3, east)-[closest(moving)],            % wait_for_mover
               3-safe(east)-[],                                        % cleared
               4-collision(r1, r3, east)-[closest(moving)],            % wait_for_mover
               5-collision(r1, r3, east)-[closest(moving)],            % give_up_waiting
               6-safe(east)-[Safe],                                    % escape_done
               7-not_safe(r1, r3, east)-[danger_quadrants(3)],         % surrounded
               8-safe(east)-[Safe],                                    % escape_done
               9-collision(r1, r3, east)-[closest(static)],            % evade
               10-safe(east)-[Safe],                                   % escape_done
               11-victory-[]                                           % goal_reached
             ],
    escape_percept(safe(south), Safe),
    foldl([T-Spec-Over, E0, E]>>( step(t1, Spec, T, Over, C),
                                  events(C, Es),
                                  findall(event(T, M, W), member(event(M, W), Es), New),
                                  append(E0, New, E)
                                ),
          Script, [], Events),
    mission_log(t1, Log),
    assertion(Log == Events),
    findall(T-M, member(event(T, M, _), Log), TMs),
    assertion(TMs == [2-wait_for_mover, 3-cleared, 4-wait_for_mover, 5-give_up_waiting,
                      6-escape_done, 7-surrounded, 8-escape_done, 9-evade,
                      10-escape_done, 11-goal_reached]).

test(tick_det, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    percept(safe(east), P),
    situation(1, [], S),
    call_cleanup(tick(t1, P, S, _), Det = true),
    assertion(Det == true),
    percept(victory, P2),
    situation(2, [], S2),
    call_cleanup(tick(t1, P2, S2, _), Det2 = true),
    assertion(Det2 == true),
    situation(3, [], S3),
    call_cleanup(tick(t1, P2, S3, _), Det3 = true),          % done
    assertion(Det3 == true).

test(tick_steadfast, [setup(start(t1, [])), cleanup(end_mission(t1)), fail]) :-
    % a wrong guess of the command fails, it does not drive the decision
    percept(safe(east), P),
    situation(1, [], S),
    tick(t1, P, S, command(west, _, _, _, _, _, _)).

test(tick_percept_not_a_list, [setup(start(t1, [])), cleanup(end_mission(t1)),
                               error(type_error(list, foo))]) :-
    situation(1, [], S),
    tick(t1, foo, S, _).

test(tick_situation_not_a_list, [setup(start(t1, [])), cleanup(end_mission(t1)),
                                 error(type_error(list, foo))]) :-
    percept(safe(east), P),
    tick(t1, P, foo, _).

test(minimal_situation, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    % only tick(T): no meta-rule that needs the rest can fire
    forall(member(T-Spec, [1-safe(east), 2-not_safe(r1, r3, east), 3-safe(north)]),
           ( percept(Spec, P),
             checked_tick(t1, P, [tick(T)], C),
             assertion(mode(C, go))
           )),
    percept(collision(r1, r3, east), PC),
    checked_tick(t1, PC, [tick(4)], C4),
    assertion(C4 = command(stop, false, goto_ball_500000, rule_19, _, wait, [_])).

test(no_rule_for_percept, [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    % no rule of the goal KB matches a not_safe percept without quadrants
    checked_tick(t1, [robot(zone, not_safe), target(direction, east)], [tick(1)], C),
    assertion(action(C, stop)),
    assertion(rule(C, no_rule)),
    assertion(kb(C, goto_ball_500000)).

%   A long random run: ticks of every kind in random order; checked_tick
%   checks the invariants of each tick.

random_tick_input(T, P, S) :-
    random_member(Spec, [ safe(D), safe(D), not_safe(TQ, OQ, D), not_safe(TQ, OQ, D),
                          collision(TQ, OQ, D), victory
                        ]),
    compass(Cs),
    random_member(D, Cs),
    random_member(TQ, [r1, r2, r3, r4]),
    random_member(OQ, [r1, r2, r3, r4]),
    percept(Spec, P),
    random_member(ESpec, [safe(D), not_safe(TQ, OQ, D), not_safe(OQ, TQ, D),
                          collision(TQ, OQ, D)]),
    percept(ESpec, EP),
    random_between(0, 4, DQ),
    random_member(Closest, [moving, static]),
    random_member(Approaching, [true, false]),
    random_member(Progress, [true, false, false, false]),
    random_member(OD, Cs),
    S0 = [ tick(T), danger_quadrants(DQ), closest(Closest), approaching(Approaching),
           progress(Progress), obstacle(direction, OD), escape(EP)
         ],
    random_permutation(S0, S).

compass([north, northeast, east, southeast, south, southwest, west, northwest]).

random_run(Agent, Options, Ticks) :-
    forall(between(1, Ticks, T),
           ( (   mission_mode(Agent, done)
             ->  three_goals(Goals),
                 start_mission(Agent, Goals, Options)
             ;   true
             ),
             random_tick_input(T, P, S),
             checked_tick(Agent, P, S, C),
             mission_state(Agent, state(Mode, _)),
             assertion(mode(C, Mode))
           )).

test(random_run_escape, [cleanup(end_mission(t1))]) :-
    set_random(seed(20240917)),
    three_goals(Goals),
    Options = [escape_kb(escape_500000), stop_patience(3), oscillation_window(5),
               detour_ticks(4)],
    start_mission(t1, Goals, Options),
    random_run(t1, Options, 3000).

test(random_run_no_escape, [cleanup(end_mission(t1))]) :-
    set_random(seed(7)),
    three_goals(Goals),
    Options = [stop_patience(2), oscillation_window(3), detour_ticks(2)],
    start_mission(t1, Goals, Options),
    random_run(t1, Options, 3000).

test(percept_without_zone_changes_nothing,
     [setup(start_escape(t1, [])), cleanup(end_mission(t1))]) :-
    step(t1, collision(r1, r3, east), 1, [closest(moving)], _),
    mission_state(t1, State0),
    mission_log(t1, Log0),
    situation(2, [closest(static)], S),
    catch(ignore(tick(t1, [target(direction, east)], S, _)), _, true),
    mission_state(t1, State),
    mission_log(t1, Log),
    assertion(State == State0),
    assertion(Log == Log0).

test(situation_without_tick_changes_nothing,
     [ setup(start_escape(t1, [])), cleanup(end_mission(t1))
     ]) :-
    % a tick that cannot be completed must not change the mission
    mission_state(t1, State0),
    percept(collision(r1, r3, east), P),
    catch(ignore(tick(t1, P, [closest(moving), approaching(false)], _)), _, true),
    mission_state(t1, State),
    mission_log(t1, Log),
    assertion(State == State0),
    assertion(Log == []).

test(unknown_agent_no_state) :-
    % a tick for an agent without a mission must not leave state behind
    percept(safe(east), P),
    situation(1, [], S),
    catch(ignore(tick(nobody, P, S, _)), _, true),
    assertion(\+ mission_state(nobody, _)),
    assertion(mission_log(nobody, [])).

% The errors of tick/4, raised before anything changes.

test(tick_unknown_agent, error(existence_error(mission, nobody))) :-
    percept(safe(east), P),
    situation(1, [], S),
    tick(nobody, P, S, _).

test(tick_unknown_agent_checked_first, error(existence_error(mission, nobody))) :-
    % no mission: that is said before what is wrong with the input
    tick(nobody, [], [], _).

test(tick_ended_mission, [setup(start(t1, [])), error(existence_error(mission, t1))]) :-
    end_mission(t1),
    percept(safe(east), P),
    situation(1, [], S),
    tick(t1, P, S, _).

test(tick_percept_without_zone,
     [ setup(start(t1, [])), cleanup(end_mission(t1)),
       error(domain_error(percept_with_zone, [target(direction, east)]))
     ]) :-
    situation(1, [], S),
    tick(t1, [target(direction, east)], S, _).

test(tick_percept_without_zone_checked_first,
     [ setup(start(t1, [])), cleanup(end_mission(t1)),
       error(domain_error(percept_with_zone, [target(direction, east)]))
     ]) :-
    tick(t1, [target(direction, east)], [], _).

test(tick_situation_without_tick,
     [ setup(start(t1, [])), cleanup(end_mission(t1)),
       forall(member(S, [ [], [progress(false)], [tick(foo)], [tick(1.0)], [tick(_)],
                          [progress(false), tick(t)], [tick(a), tick(1)] ])),
       error(domain_error(situation_with_tick, S))
     ]) :-
    percept(safe(east), P),
    tick(t1, P, S, _).

test(tick_input_checked_when_done,
     [ setup(start(t1, [])), cleanup(end_mission(t1)),
       error(domain_error(situation_with_tick, [progress(false)]))
     ]) :-
    step(t1, victory, 1, [], _),
    percept(safe(east), P),
    tick(t1, P, [progress(false)], _).

%   bad_ticks(+Agent, +PerceptSpec): ticks that raise an error, with the
%   percept of PerceptSpec where the error is in the situation.

bad_ticks(Agent, Spec) :-
    percept(Spec, P),
    situation(0, [progress(false)], S0),
    selectchk(tick(0), S0, NoTick),
    forall(member(Pc-S, [ P-NoTick,
                          P-[tick(foo)|NoTick],
                          P-[tick(_)|NoTick],
                          [target(direction, east)]-S0
                        ]),
           catch(tick(Agent, Pc, S, _), error(domain_error(_, _), _), true)).

test(bad_ticks_change_no_stop_count,
     [ setup(start_escape(t1, [stop_patience(4)])), cleanup(end_mission(t1)) ]) :-
    Moving = [closest(moving), approaching(false)],
    step(t1, collision(r1, r3, east), 1, Moving, _),
    step(t1, collision(r1, r3, east), 2, Moving, _),
    bad_ticks(t1, collision(r1, r3, east)),
    step(t1, collision(r1, r3, east), 3, Moving, C3),
    assertion(C3 = command(stop, false, goto_ball_500000, rule_19, _, wait, [])),
    step(t1, collision(r1, r3, east), 4, Moving, C4),
    assertion(event_names(C4, [give_up_waiting])).

test(bad_ticks_change_no_oscillation_watch,
     [ setup(start(t1, [oscillation_window(4), detour_ticks(3)])), cleanup(end_mission(t1)) ]) :-
    step(t1, safe(northeast), 1, [progress(false)], _),
    step(t1, not_safe(r1, r3, northeast), 2, [progress(false)], _),
    bad_ticks(t1, safe(northeast)),
    bad_ticks(t1, not_safe(r1, r3, northeast)),
    step(t1, not_safe(r1, r3, northeast), 3, [progress(false)], C3),
    assertion(C3 = command(east, false, goto_ball_500000, rule_3, _, go, [])),
    step(t1, safe(northeast), 4, [progress(false)], C4),
    assertion(C4 = command(east, false, goto_ball_500000, detour, _, detour(left, 2),
                           [event(oscillation, _)])).

:- end_tests(cognitive_invariants).


                 /*******************************
                 *          TWO AGENTS          *
                 *******************************/

:- begin_tests(cognitive_agents, [setup(unit_setup), cleanup(unit_cleanup)]).

test(separate_missions, [cleanup((end_mission(a1), end_mission(a2)))]) :-
    start_escape(a1, []),
    two_goals(Goals2),
    start_mission(a2, Goals2, []),
    step(a1, not_safe(r1, r3, northeast), 1, [danger_quadrants(3)], C1),
    assertion(mode(C1, escape)),
    step(a2, not_safe(r1, r3, northeast), 1, [danger_quadrants(3)], C2),
    % a2 has no escape KB: not surrounded
    assertion(C2 = command(east, false, goto_ball_500000, rule_3, _, go, [])),
    step(a2, victory, 2, [], C3),
    assertion(advance(C3, true)),
    assertion(mission_state(a2, state(go, [goal(post, goto_ball_500000)]))),
    assertion(mission_state(a1, state(escape, [goal(ball, goto_ball_500000)]))),
    escape_percept(not_safe(r1, r1, south), E),
    step(a1, not_safe(r1, r3, northeast), 2, [danger_quadrants(3), E], C4),
    assertion(C4 = command(west, false, escape_500000, rule_1, _, escape, [])),
    mission_log(a1, L1),
    mission_log(a2, L2),
    assertion(L1 = [event(1, surrounded, _)]),
    assertion(L2 = [event(2, goal_reached, _)]),
    end_mission(a1),
    assertion(\+ mission_state(a1, _)),
    assertion(mission_state(a2, state(go, _))),
    assertion(mission_log(a2, L2)).

test(separate_counters, [cleanup((end_mission(a1), end_mission(a2)))]) :-
    start_escape(a1, [stop_patience(3)]),
    start_escape(a2, [stop_patience(3)]),
    Moving = [closest(moving), approaching(false)],
    step(a1, collision(r1, r3, east), 1, Moving, _),
    step(a1, collision(r1, r3, east), 2, Moving, _),
    step(a2, safe(east), 1, [], _),
    step(a2, collision(r1, r3, east), 2, Moving, _),
    step(a1, collision(r1, r3, east), 3, Moving, A3),
    step(a2, collision(r1, r3, east), 3, Moving, B3),
    assertion(event_names(A3, [give_up_waiting])),
    assertion(mode(A3, escape)),
    assertion(mode(B3, wait)),
    assertion(events(B3, [])),
    step(a2, collision(r1, r3, east), 4, Moving, B4),
    assertion(event_names(B4, [give_up_waiting])).

test(separate_detours, [cleanup((end_mission(a1), end_mission(a2)))]) :-
    start(a1, [oscillation_window(4), detour_ticks(3)]),
    start(a2, [oscillation_window(4), detour_ticks(3)]),
    forall(between(1, 4, T),
           ( oscillating(northeast, T, SpecA, OverA),
             step(a1, SpecA, T, OverA, _),
             oscillating(northwest, T, SpecB, _),
             step(a2, SpecB, T, [progress(true)], _)
           )),
    assertion(mission_mode(a1, detour(left, 2))),
    assertion(mission_mode(a2, go)),
    forall(between(5, 8, T),
           ( oscillating(northwest, T, SpecB, OverB),
             step(a2, SpecB, T, OverB, _)
           )),
    assertion(mission_mode(a2, detour(right, 2))),
    assertion(mission_mode(a1, detour(left, 2))).

:- end_tests(cognitive_agents).


                 /*******************************
                 *         DELIBERATION         *
                 *******************************/

%   Missions with the world option: the F180 field and the trained
%   robot (radius 0.09, one move 0.05 m a tick of 0.1 s, zones 0.10,
%   0.25, 0.50).  Percepts are made up as above; the situation adds the
%   robot's and the goal's positions and the sensed obstacles.

world_option(world(6.05, 4.05, 0.09, 0.09, 0.05, 0.1, 0.1, 0.25, 0.5)).

start_world(Agent, Statics, Options) :-
    world_option(World),
    append(Options, [plan_ahead(false)], Options1),    % an option given first wins
    start_escape(Agent, [World, static_obstacles(Statics)|Options1]).

%   A wall across the way from (1, 2) to (5, 2): x = 3, y from 1.2 to 2.8.
wall_statics(Os) :-
    findall(o(3.0, Y, 0.09), ( between(0, 10, K), Y is 1.2 + 0.16 * K ), Os).

%   A sealed ring of radius 0.5 round (3, 2).
ring_statics(Os) :-
    findall(o(X, Y, 0.09),
            ( between(0, 23, K), A is K * pi / 12,
              X is 3.0 + 0.5 * cos(A), Y is 2.0 + 0.5 * sin(A) ),
            Os).

at(RX, RY, GX, GY, Obstacles, [robot(RX, RY), goal(GX, GY), obstacles(Obstacles)]).

:- begin_tests(cognitive_deliberation, [setup(unit_setup), cleanup(unit_cleanup)]).

test(unreachable_goal_in_collision_band, [cleanup(end_mission(t1))]) :-
    % every point within rad_vz of (3.1, 2) is within 0.2 m of the
    % obstacle's centre: inside its collision band (0.25)
    start_world(t1, [o(3.0, 2.0, 0.09)], []),
    at(1.0, 2.0, 3.1, 2.0, [], At),
    step(t1, safe(east), 0, At, C0),
    C0 = command(stop, false, goto_ball_500000, unreachable, _, unreachable,
                 [event(unreachable_goal, Reason)]),
    assertion(sub_atom(Reason, _, _, _, 'collision band')),
    % the mission is over: every later tick holds still and says so
    step(t1, safe(east), 1, At, C1),
    assertion(C1 == command(stop, false, none, none, 0.0, unreachable, [])).

test(unreachable_goal_without_route, [cleanup(end_mission(t1))]) :-
    ring_statics(Ring),
    start_world(t1, Ring, []),
    at(1.0, 2.0, 3.0, 2.0, [], At),
    step(t1, safe(east), 0, At, C0),
    C0 = command(stop, false, _, unreachable, _, unreachable, [event(unreachable_goal, Reason)]),
    assertion(sub_atom(Reason, _, _, _, 'no route')).

test(goal_beside_obstacle_is_reachable, [cleanup(end_mission(t1))]) :-
    % the goal 0.2 m from an obstacle's centre is in its band, but part
    % of its victory zone is not: no outcome, the mission goes on
    start_world(t1, [o(3.0, 2.0, 0.09)], []),
    at(1.0, 2.0, 3.2, 2.0, [], At),
    step(t1, safe(east), 0, At, C0),
    assertion(C0 = command(east, false, goto_ball_500000, rule_17, _, go, [])).

test(final_approach, [cleanup(end_mission(t1))]) :-
    % near that goal, in the obstacle's collision zone, the KB says stop:
    % the final approach moves straight at the goal instead
    start_world(t1, [o(3.0, 2.0, 0.09)], []),
    at(3.3, 2.3, 3.2, 2.0, [o(3.0, 2.0, 0.09, 0.0, 0.0)], At),
    step(t1, collision(r3, r3, southwest), 0, [closest(static)|At], C0),
    assertion(C0 = command(southwest, false, goto_ball_500000, approach, _, approach,
                           [event(final_approach, 'goto_ball_500000 -> approach')])).

test(give_up, [cleanup(end_mission(t1))]) :-
    % give_up_ticks ticks without a step closer to the goal
    start_world(t1, [], [give_up_ticks(5)]),
    at(1.0, 2.0, 5.0, 2.0, [], At),
    quiet(t1, 1, 4, stale(At), command(east, false, goto_ball_500000, rule_17, _, go, [])),
    step(t1, safe(east), 5, [progress(false)|At], C5),
    C5 = command(stop, false, goto_ball_500000, gave_up, _, gave_up, [event(give_up, Reason)]),
    assertion(Reason == 'no step closer to the goal in 5 ticks').

stale(At, _, safe(east), [progress(false)|At]).

test(shield_vetoes_head_on_mover, [cleanup(end_mission(t1))]) :-
    % a mover 0.3 m east, coming west at 0.4 m/s: east would touch it
    start_world(t1, [], []),
    Mover = o(1.3, 2.0, 0.09, -0.4, 0.0),
    at(1.0, 2.0, 5.0, 2.0, [Mover], At),
    situation(0, At, S),
    assertion(shield_move(t1, S, east, false, _)),
    step(t1, safe(east), 0, At, C0),
    C0 = command(Action, false, goto_ball_500000, Rule, _, go, [event(shield, What)]),
    assertion(Rule == shield),
    assertion(Action \== east),
    assertion(shield_move(t1, S, Action, true, _)),
    assertion(sub_atom(What, 0, _, _, 'vetoed east')).

test(shield_lets_safe_move_pass, [cleanup(end_mission(t1))]) :-
    start_world(t1, [], []),
    at(1.0, 2.0, 5.0, 2.0, [o(1.0, 3.0, 0.09, 0.0, -0.1)], At),
    step(t1, safe(east), 0, At, C0),
    assertion(C0 = command(east, false, goto_ball_500000, rule_17, _, go, [])).

test(shield_move_gap) :-
    % a static obstacle 0.3 m east: one move east leaves 0.3 - 0.05 - 0.18
    start_world(t1, [], []),
    situation(0, [robot(1.0, 2.0), obstacles([o(1.3, 2.0, 0.09, 0.0, 0.0)])], S),
    shield_move(t1, S, east, Safe, Gap),
    end_mission(t1),
    assertion(Safe == true),
    assertion(approx(Gap, 0.07)).

test(plan_route_round_wall, [cleanup(end_mission(t1))]) :-
    wall_statics(Wall),
    start_world(t1, Wall, []),
    at(1.0, 2.0, 5.0, 2.0, [], At),
    plan_route(t1, At, [], 0.08, route(WPs)),
    assertion(WPs = [_|_]),
    % every leg of the route keeps clear of the wall
    append([p(1.0, 2.0)|WPs], [p(5.0, 2.0)], Points),
    forall(append(_, [p(AX, AY), p(BX, BY)|_], Points),
           assertion(cognitive:line_clear(AX, AY, BX, BY, Wall, 0.09))).

test(plans_leave_the_shared_grid_as_it_was_made, [cleanup(end_mission(t1))]) :-
    % the planner's grid is made once for the field's shape and shared by
    % every plan (shared_grid/6): each plan's marks (the obstacles', the
    % search's g, closed cells) are undone when it ends, with a route, with
    % none, and when the plan is stopped by an error, so that the next
    % plan starts on a grid with nothing but the frame in it, the same
    % term new_grid/6 makes; and the same plan gives the same route
    wall_statics(Wall),
    start_world(t1, Wall, []),
    at(1.0, 2.0, 5.0, 2.0, [], At),
    plan_route(t1, At, [], 0.08, route(WPs)),
    assertion(shared_grid_fresh),
    ring_statics(Ring),
    cognitive:plan_undone([], Ring, 6.05, 4.05, 0.09, 0.5, 0.1, 0.0, 1.0, 2.0, 3.0, 2.0, R2, _),
    assertion(R2 = no_route(_)),
    assertion(shared_grid_fresh),
    catch(cognitive:plan_undone([o(3.0, 2.0, 0.09), o(x, 2.0, 0.09)], Wall, 6.05, 4.05, 0.09, 0.5, 0.1, 0.08,
                                1.0, 2.0, 5.0, 2.0, _, _),
          error(type_error(evaluable, x/0), _), true),
    assertion(shared_grid_fresh),
    cognitive:plan_undone([], Wall, 6.05, 4.05, 0.09, 0.5, 0.1, 0.08, 1.0, 2.0, 5.0, 2.0, R3, _),
    assertion(R3 == route(WPs)).

shared_grid_fresh :-
    nb_getval('$qlkb_cognitive_grid', g(shape(Res, I0, I1, J0, J1), Grid)),
    cognitive:new_grid(Res, I0, I1, J0, J1, Fresh),
    Grid =@= Fresh.

test(plan_route_sealed_ring, [cleanup(end_mission(t1))]) :-
    ring_statics(Ring),
    start_world(t1, Ring, []),
    at(1.0, 2.0, 3.0, 2.0, [], At),
    plan_route(t1, At, [], 0.0, Result),
    assertion(Result = no_route(_)).

test(oscillation_plans_subgoals, [cleanup(end_mission(t1))]) :-
    % with the geometry, the first answer to an oscillation is a plan:
    % its waypoints head the agenda as subgoals, ending on the goal
    wall_statics(Wall),
    start_world(t1, Wall, [oscillation_window(4), detour_ticks(3)]),
    at(2.6, 2.0, 5.0, 2.0, [], At),
    plan_oscillation(t1, At, C4),
    C4 = command(_, false, goto_ball_500000, _, _, subgoal, [event(oscillation, What)]),
    assertion(sub_atom(What, 0, _, _, 'planned a route')),
    mission_goals(t1, Goals),
    assertion(Goals = [subgoal(_, _)|_]),
    assertion(append(_, [subgoal(5.0, 2.0), goal(ball, goto_ball_500000)], Goals)).

plan_oscillation(Agent, At, C4) :-
    forall(between(1, 3, T),
           ( oscillating(east, T, Spec, Over),
             append(Over, At, Over1),
             step(Agent, Spec, T, Over1, _)
           )),
    oscillating(east, 4, Spec4, Over4),
    append(Over4, At, Over4a),
    step(Agent, Spec4, 4, Over4a, C4).

test(subgoal_percept_and_reached, [cleanup(end_mission(t1))]) :-
    wall_statics(Wall),
    start_world(t1, Wall, [oscillation_window(4), detour_ticks(3)]),
    at(2.6, 2.0, 5.0, 2.0, [], At),
    plan_oscillation(t1, At, _),
    mission_goals(t1, [subgoal(X, Y)|Rest]),
    % the KB now pursues the subgoal: seen from below it, it is north
    % (r2 or r1), whatever the goal's percept says
    X1 is X, Y1 is Y - 1.0,
    at(X1, Y1, 5.0, 2.0, [], Below),
    step(t1, safe(east), 5, [progress(true)|Below], C5),
    assertion(C5 = command(north, false, goto_ball_500000, rule_17, _, subgoal, [])),
    % within waypoint_reach of it: popped
    X2 is X + 0.05,
    at(X2, Y, 5.0, 2.0, [], Near),
    step(t1, safe(east), 6, [progress(true)|Near], C6),
    events(C6, [event(subgoal_reached, _)|_]),
    assertion(mission_goals(t1, Rest)).

test(subgoal_blocked_replans, [cleanup(end_mission(t1))]) :-
    wall_statics(Wall),
    start_world(t1, Wall, [oscillation_window(4), detour_ticks(3)]),
    at(2.6, 2.0, 5.0, 2.0, [], At),
    plan_oscillation(t1, At, _),
    mission_goals(t1, [subgoal(X, Y)|_]),
    % a mover now stands on the subgoal
    at(2.6, 2.0, 5.0, 2.0, [o(X, Y, 0.09, 0.1, 0.0)], Blocked),
    step(t1, safe(east), 5, [progress(false)|Blocked], C5),
    event_names(C5, Names),
    assertion(memberchk(subgoal_blocked, Names)),
    mission_goals(t1, [subgoal(X1, Y1)|_]),
    assertion((X1, Y1) \== (X, Y)).

test(slow_progress_plans, [cleanup(end_mission(t1))]) :-
    % the robot keeps its distance to the goal for a whole window
    % (oscillation_window 4), in one zone: not an oscillation, but slow
    wall_statics(Wall),
    start_world(t1, Wall, [oscillation_window(4)]),
    at(2.6, 2.0, 5.0, 2.0, [], At),
    quiet(t1, 1, 3, stale(At), command(east, false, goto_ball_500000, rule_17, _, go, [])),
    step(t1, safe(east), 4, [progress(false)|At], C4),
    assertion(C4 = command(_, false, goto_ball_500000, _, _, subgoal,
                           [event(slow_progress, _)])).

test(goal_reached_by_the_world, [cleanup(end_mission(t1))]) :-
    two_goals(Goals),
    start_mission(t1, Goals, []),
    step(t1, safe(east), 1, [], _),
    goal_reached(t1, 1, 2),
    assertion(mission_goals(t1, [goal(post, goto_ball_500000)])),
    assertion(mission_mode(t1, go)),
    goal_reached(t1, 1, 3),                       % not ahead: nothing
    assertion(mission_goals(t1, [goal(post, goto_ball_500000)])),
    goal_reached(t1, 2, 4),
    assertion(mission_mode(t1, done)),
    mission_log(t1, Log),
    assertion(Log = [event(2, world_goal_reached, 'the world says ball is reached'),
                     event(4, world_goal_reached, 'the world says post is reached')]).

test(plan_ahead, [cleanup(end_mission(t1))]) :-
    % with plan_ahead, a wall across the straight way is planned round
    % on the goal's first tick, before any stall
    wall_statics(Wall),
    start_world(t1, Wall, [plan_ahead(true)]),
    at(1.0, 2.0, 5.0, 2.0, [], At),
    step(t1, safe(east), 0, At, C0),
    C0 = command(_, false, goto_ball_500000, _, _, subgoal, [event(plan_ahead, What)]),
    assertion(sub_atom(What, 0, _, _, 'planned a route')),
    % not on a later tick
    step(t1, safe(east), 1, At, C1),
    event_names(C1, Names1),
    assertion(\+ memberchk(plan_ahead, Names1)).

test(no_plan_ahead_on_a_clear_way, [cleanup(end_mission(t1))]) :-
    wall_statics(Wall),
    start_world(t1, Wall, [plan_ahead(true)]),
    at(1.0, 3.5, 5.0, 3.5, [], At),
    step(t1, safe(east), 0, At, C0),
    assertion(C0 = command(east, false, goto_ball_500000, rule_17, _, go, [])).

test(approaching_mover_left_to_the_shield, [cleanup(end_mission(t1))]) :-
    % with the shield watching, a mover coming at the robot in the
    % collision zone is not a reason to hand over to the escape KB: the
    % robot waits, the shield vetoes holding still, and the goal's KB
    % stays in charge
    start_world(t1, [], []),
    Mover = o(1.2, 2.0, 0.09, -0.4, 0.0),
    at(1.0, 2.0, 5.0, 2.0, [Mover], At),
    step(t1, collision(r1, r1, east), 0, [closest(moving), approaching(true)|At], C0),
    C0 = command(Action, false, goto_ball_500000, shield, _, wait,
                 [event(wait_for_mover, _), event(shield, What)]),
    assertion(sub_atom(What, 0, _, _, 'vetoed stop')),
    assertion(memberchk(Action, [west, northwest, southwest])).

test(movers_never_make_a_goal_unreachable, [cleanup(end_mission(t1))]) :-
    % the robot inside a ring whose gap (east) a big mover blocks: round
    % the mover there is no route, round the static ring there is one;
    % the answer to the stall is that route, not `unreachable`
    findall(o(X, Y, 0.09),
            ( between(3, 21, K), A is K * pi / 12,
              X is 3.0 + 0.8 * cos(A), Y is 2.0 + 0.8 * sin(A) ),
            Ring),
    start_world(t1, Ring, [oscillation_window(4)]),
    Mover = o(3.75, 2.0, 0.6, 0.0, 0.1),
    at(2.6, 2.0, 5.0, 2.0, [Mover], At),
    situation(0, At, S0),
    plan_route(t1, S0, [o(3.75, 2.0, 0.65)], 0.0, Blocked),
    assertion(Blocked = no_route(_)),
    quiet(t1, 1, 3, stale(At), command(east, false, goto_ball_500000, rule_17, _, go, [])),
    step(t1, safe(east), 4, [progress(false)|At], C4),
    assertion(C4 = command(_, false, goto_ball_500000, _, _, subgoal, [event(slow_progress, _)|_])).

test(reaim_when_the_mover_leaves_the_way_free, [cleanup(end_mission(t1))]) :-
    % the KB's not-safe rule steps east, away from the goal (west), from
    % a mover south-east of the robot that moves away east: the move
    % west keeps far more than the collision band's gap, and no static
    % obstacle is near the way, so the robot heads for the goal
    start_world(t1, [], []),
    Mover = o(1.25, 1.75, 0.09, 0.3, 0.0),
    at(1.0, 2.0, 0.3, 2.0, [Mover], At),
    step(t1, not_safe(r1, r3, west), 0, [closest(moving)|At], C0),
    assertion(C0 = command(west, false, goto_ball_500000, reaim, _, go, [])).

test(reaim_when_a_static_obstacle_is_sensed_before_the_mover, [cleanup(end_mission(t1))]) :-
    % as above, with a static obstacle north-east of the robot, off the
    % way, sensed first: a mover is sensed all the same (the re-aim once
    % looked at the first sensed obstacle's motion only, and kept the
    % KB's east here)
    Static = o(1.6, 2.6, 0.09),
    start_world(t1, [Static], []),
    Mover = o(1.25, 1.75, 0.09, 0.3, 0.0),
    at(1.0, 2.0, 0.3, 2.0, [o(1.6, 2.6, 0.09, 0.0, 0.0), Mover], At),
    step(t1, not_safe(r1, r3, west), 0, [closest(moving)|At], C0),
    assertion(C0 = command(west, false, goto_ball_500000, reaim, _, go, [])).

test(reaim_sidesteps_to_a_move_within_90_degrees, [cleanup(end_mission(t1))]) :-
    % the goal west, a mover coming east along the way: west, northwest
    % and southwest bring it close, so the KB's east is replaced by the
    % safe move nearest the goal's direction, north or south
    start_world(t1, [], []),
    Mover = o(0.6, 2.0, 0.09, 0.3, 0.0),
    at(1.0, 2.0, 0.3, 2.0, [Mover], At),
    situation(0, At, S),
    shield_move(t1, S, west, _, GW),
    assertion(GW < 0.07),
    step(t1, not_safe(r1, r3, west), 0, [closest(moving)|At], C0),
    C0 = command(Action, false, goto_ball_500000, Rule, _, go, _),
    assertion(Rule == reaim),
    assertion(memberchk(Action, [north, south])),
    assertion((shield_move(t1, S, Action, _, G), G >= 0.07)).

test(no_reaim_by_a_static_obstacle, [cleanup(end_mission(t1))]) :-
    % the closest obstacle is static: the KB's not-safe rule keeps its move
    start_world(t1, [o(1.3, 1.7, 0.09)], []),
    at(1.0, 2.0, 0.3, 2.0, [o(1.3, 1.7, 0.09, 0.0, 0.0)], At),
    step(t1, not_safe(r1, r3, west), 0, [closest(static)|At], C0),
    assertion(C0 = command(east, false, goto_ball_500000, rule_3, _, go, [])).

test(no_reaim_when_the_way_passes_a_static_not_safe_zone, [cleanup(end_mission(t1))]) :-
    % a static obstacle on the straight way to the goal: the KB decides
    start_world(t1, [o(0.6, 2.0, 0.09)], []),
    Mover = o(1.25, 1.75, 0.09, 0.3, 0.0),
    at(1.0, 2.0, 0.3, 2.0, [Mover], At),
    step(t1, not_safe(r1, r3, west), 0, [closest(moving)|At], C0),
    assertion(C0 = command(east, false, goto_ball_500000, rule_3, _, go, [])).

test(subgoal_popped_once_movers_leave_the_way, [cleanup(end_mission(t1))]) :-
    % a route planned round a mover: once the mover has moved off (far
    % north, going north) and no static obstacle is near, the subgoal
    % is popped and the robot pursues the goal with its KB
    start_world(t1, [], []),
    cognitive:agenda(t1, Goals),
    cognitive:set_agenda(t1, [subgoal(1.5, 2.6)|Goals]),
    cognitive:set_mode(t1, subgoal),
    at(1.0, 2.0, 3.0, 2.0, [o(1.6, 3.2, 0.09, 0.0, 0.3)], At),
    step(t1, safe(east), 0, At, C0),
    assertion(C0 = command(east, false, goto_ball_500000, rule_17, _, go, [event(subgoal_reached, _)])).

test(subgoal_kept_while_a_mover_bars_the_way, [cleanup(end_mission(t1))]) :-
    % the mover crosses the straight way right ahead: the subgoal stays
    start_world(t1, [], []),
    cognitive:agenda(t1, Goals),
    cognitive:set_agenda(t1, [subgoal(1.5, 2.6)|Goals]),
    cognitive:set_mode(t1, subgoal),
    at(1.0, 2.0, 3.0, 2.0, [o(1.3, 1.8, 0.09, 0.0, 0.2)], At),
    step(t1, safe(east), 0, At, C0),
    C0 = command(_, false, goto_ball_500000, _, _, subgoal, Events),
    assertion(\+ memberchk(event(subgoal_reached, _), Events)).

test(reaim_takes_a_move_that_keeps_the_band_surface_gap, [cleanup(end_mission(t1))]) :-
    % the goal west, the KB's not-safe rule east; a mover south-west,
    % going south: the move west keeps 0.11 m of surface gap over the
    % shield's horizon, more than the collision band's surface gap
    % (rad_col less both radii, 0.07 m) though less than rad_col less
    % one radius (0.16 m): it is the move taken, not a detour north-west
    start_world(t1, [], []),
    Mover = o(0.72, 1.78, 0.09, 0.0, -0.15),
    at(1.0, 2.0, 0.3, 2.0, [Mover], At),
    situation(0, At, S),
    shield_move(t1, S, west, true, GW),
    assertion((GW >= 0.07, GW < 0.16)),
    step(t1, not_safe(r1, r3, west), 0, [closest(moving)|At], C0),
    assertion(C0 = command(west, false, goto_ball_500000, reaim, _, go, [])).

test(final_step_into_the_victory_zone, [cleanup(end_mission(t1))]) :-
    % the goal 0.126 m away, north-east: the KB's not-safe rule 1 steps
    % south-east, which ends 0.113 m from it; north-east and east end
    % inside the victory zone (0.1 m), and the mover sensed leaves them
    % safe: the robot takes the step with the larger predicted gap
    start_world(t1, [], []),
    Mover = o(1.4, 1.8, 0.09, 0.2, -0.1),
    at(1.0, 2.0, 1.12, 2.04, [Mover], At),
    step(t1, not_safe(r1, r1, northeast), 0, At, C0),
    assertion(C0 = command(northeast, false, goto_ball_500000, final_step, _, go, [])),
    cognitive:move_vector(northeast, UX, UY),
    X is 1.0 + 0.05 * UX, Y is 2.0 + 0.05 * UY,
    assertion(sqrt((X - 1.12)**2 + (Y - 2.04)**2) =< 0.1).

test(no_final_step_when_the_kb_gets_there, [cleanup(end_mission(t1))]) :-
    % in the safe zone the KB heads east, into the victory zone itself
    start_world(t1, [], []),
    at(1.0, 2.0, 1.12, 2.04, [], At),
    step(t1, safe(east), 0, At, C0),
    assertion(C0 = command(east, false, goto_ball_500000, rule_17, _, go, [])).

test(no_final_step_into_a_mover, [cleanup(end_mission(t1))]) :-
    % a mover comes west along the way: the steps that end in the
    % victory zone (north-east, east) are unsafe; no final step
    start_world(t1, [], []),
    Mover = o(1.3, 2.05, 0.09, -0.3, 0.0),
    at(1.0, 2.0, 1.12, 2.04, [Mover], At),
    situation(0, At, S),
    assertion(\+ shield_move(t1, S, northeast, true, _)),
    assertion(\+ shield_move(t1, S, east, true, _)),
    step(t1, not_safe(r1, r1, northeast), 0, At, C0),
    C0 = command(Action, false, goto_ball_500000, Rule, _, go, _),
    assertion(Rule \== final_step),
    assertion(\+ memberchk(Action, [northeast, east])).

test(steady_holds_still_rather_than_turn_about, [cleanup(end_mission(t1))]) :-
    % east last tick; now the KB says west (towards the goal), with a
    % mover sensed that leaves holding still safe: the robot holds
    start_world(t1, [], []),
    at(1.0, 2.0, 0.3, 2.0, [], At0),
    step(t1, safe(east), 0, At0, C0),
    assertion(C0 = command(east, false, goto_ball_500000, rule_17, _, go, [])),
    Mover = o(1.3, 2.3, 0.09, 0.3, 0.0),
    at(1.05, 2.0, 0.3, 2.0, [Mover], At1),
    step(t1, not_safe(r2, r1, west), 1, At1, C1),
    assertion(C1 = command(stop, false, goto_ball_500000, steady, _, go, [])),
    % the tick after holding still, the move is free
    step(t1, not_safe(r2, r1, west), 2, At1, C2),
    assertion(C2 = command(west, false, goto_ball_500000, rule_5, _, go, [])).

test(steady_keeps_its_move_when_holding_still_is_unsafe, [cleanup(end_mission(t1))]) :-
    % east last tick; a mover comes at the robot from the south-west:
    % the shield vetoes the KB's west for north-west, an about-turn;
    % holding still is unsafe, east keeps the band's surface gap, so
    % the robot goes on east, and the veto's text says so
    start_world(t1, [], []),
    at(1.0, 2.0, 0.3, 2.0, [], At0),
    step(t1, safe(east), 0, At0, _),
    Mover = o(0.85, 1.8, 0.09, 0.3, 0.3),
    at(1.05, 2.0, 0.3, 2.0, [Mover], At1),
    situation(1, At1, S1),
    assertion(\+ shield_move(t1, S1, stop, true, _)),
    step(t1, not_safe(r2, r1, west), 1, At1, C1),
    assertion(C1 = command(east, false, goto_ball_500000, steady, _, go, [event(shield, _)])),
    C1 = command(_, _, _, _, _, _, [event(shield, What)]),
    assertion(sub_atom(What, 0, _, _, 'vetoed west')),
    assertion(sub_atom(What, _, _, _, 'then east (steady')).

test(no_steady_among_static_obstacles, [cleanup(end_mission(t1))]) :-
    % the same about-turn with a static obstacle sensed: the KB's move
    start_world(t1, [o(1.3, 2.3, 0.09)], []),
    at(1.0, 2.0, 0.3, 2.0, [], At0),
    step(t1, safe(east), 0, At0, _),
    at(1.05, 2.0, 0.3, 2.0, [o(1.3, 2.3, 0.09, 0.0, 0.0)], At1),
    step(t1, not_safe(r2, r1, west), 1, [closest(static)|At1], C1),
    assertion(C1 = command(west, false, goto_ball_500000, rule_5, _, go, [])).

test(no_steady_for_a_right_angle, [cleanup(end_mission(t1))]) :-
    % east last tick, north now (90 degrees): not an about-turn
    start_world(t1, [], []),
    at(1.0, 2.0, 0.9, 3.0, [], At0),
    step(t1, safe(east), 0, At0, _),
    Mover = o(1.3, 2.3, 0.09, 0.3, 0.0),
    at(1.05, 2.0, 0.9, 3.0, [Mover], At1),
    step(t1, not_safe(r2, r3, north), 1, At1, C1),
    assertion(C1 = command(north, false, goto_ball_500000, rule_7, _, go, [])).

test(about_turn_180_lets_a_135_degree_turn_pass, [cleanup(end_mission(t1))]) :-
    % east last tick, north-west now (135 degrees): with about_turn(180)
    % only reversals are about-turns, so the KB's move stands; with the
    % default (135) the same turn is held
    start_world(t1, [], [about_turn(180.0)]),
    at(1.0, 2.0, 0.3, 3.0, [], At0),
    step(t1, safe(east), 0, At0, _),
    Mover = o(1.3, 2.3, 0.09, 0.3, 0.0),
    at(1.05, 2.0, 0.3, 3.0, [Mover], At1),
    step(t1, safe(northwest), 1, At1, C1),
    assertion(C1 = command(northwest, false, goto_ball_500000, rule_17, _, go, [])),
    start_world(t1, [], []),
    step(t1, safe(east), 0, At0, _),
    step(t1, safe(northwest), 1, At1, C2),
    assertion(C2 = command(stop, false, goto_ball_500000, steady, _, go, [])).

test(final_step_spare_decides_which_steps_end_inside, [cleanup(end_mission(t1))]) :-
    % the goal 0.126 m north-east: north-east ends 0.085 m from it and
    % east 0.081 m; with final_step_spare(0.017) only east ends within
    % 0.083 m of it, and it is the step taken (by default, both do and
    % north-east comes first); with 0.05 neither does, and the KB's move
    % stands
    start_world(t1, [], [final_step_spare(0.017)]),
    at(1.0, 2.0, 1.12, 2.04, [], At),
    step(t1, not_safe(r1, r1, northeast), 0, At, C0),
    assertion(C0 = command(east, false, goto_ball_500000, final_step, _, go, [])),
    start_world(t1, [], [final_step_spare(0.05)]),
    step(t1, not_safe(r1, r1, northeast), 0, At, C1),
    assertion(C1 = command(southeast, false, goto_ball_500000, rule_1, _, go, [])).

test(bad_about_turn, [error(domain_error(positive_number, 0.0))]) :-
    start_mission(t1, [goal(ball, goto_ball_500000)], [about_turn(0.0)]).

test(bad_world_option, [error(domain_error(positive_number, -1))]) :-
    start_mission(t1, [goal(ball, goto_ball_500000)],
                  [world(6.05, 4.05, 0.09, 0.09, 0.05, 0.1, 0.1, 0.25, -1)]).

%   The goal verdict's shortcut (no_route_with_contact/3): with plan_ahead
%   on, a route with the plan's margin from the robot's own cell to the
%   goal's stands for the route with contact.  Over random worlds of
%   static obstacles (walls of them across the way, so that the straight
%   way is often blocked) the verdict is the one the plan with contact
%   alone gives.

contact_verdict(Agent, S, V) :-
    cognitive:setting(Agent, world, world(L, W, R, OR, _, _, VZ, Col, _)),
    memberchk(goal(GX, GY), S), memberchk(robot(RX, RY), S),
    cognitive:setting(Agent, statics, Os),
    (   \+ cognitive:victory_point(GX, GY, VZ, L, W, R, OR, Col, Os)
    ->  V = band
    ;   \+ cognitive:line_clear(RX, RY, GX, GY, Os, R),
        cognitive:plan_route(Agent, S, [], 0.0, no_route(Why))
    ->  atom_concat('unreachable: ', Why, Reason),
        V = unreachable(Reason)
    ;   cognitive:in_band(GX, GY, OR, Col, Os)
    ->  V = approach
    ;   V = clear
    ).

verdict_kind(unreachable(Why), K) :-
    !,
    (   sub_atom(Why, _, _, _, 'victory zone')
    ->  K = band
    ;   K = unreachable(Why)
    ).
verdict_kind(V, V).

random_wall_world(Seed, Statics, At) :-
    % a wall across the field at X, from Y0 up, of N obstacles 0.17 m apart
    % (from 26 on it closes the field: the goal unreachable), up to three
    % others anywhere, and half the time one 0.19-0.25 m from the robot
    % (its cell free with contact, not with the plan's margin)
    set_random(seed(Seed)),
    random_between(2, 30, N),
    X is 1.5 + random_float * 3.0,
    Y0 is random_float * 3.0 - 1.0,
    findall(o(X, Y, 0.09), ( between(1, N, K), Y is Y0 + 0.17 * K ), Wall),
    random_between(0, 3, M),
    findall(o(OX, OY, 0.09), ( between(1, M, _), OX is 0.3 + random_float * 5.4, OY is 0.3 + random_float * 3.4 ), Others),
    RY is 0.3 + random_float * 3.4, GY is 0.2 + random_float * 3.6,
    (   random_float < 0.5
    ->  D is 0.19 + random_float * 0.06, A is random_float * 2 * pi,
        NX is 0.6 + D * cos(A), NY is RY + D * sin(A),
        Near = [o(NX, NY, 0.09)]
    ;   Near = []
    ),
    append([Wall, Others, Near], Statics),
    at(0.6, RY, 5.4, GY, [], At).

test(verdict_shortcut_is_the_contact_plans_verdict, [forall(between(1, 200, Seed)), cleanup(end_mission(v1))]) :-
    random_wall_world(Seed, Statics, At),
    world_option(World),
    start_escape(v1, [World, static_obstacles(Statics), plan_ahead(true)]),
    situation(0, At, S),
    (   cognitive:goal_verdict(v1, S, V)
    ->  true
    ;   V = none
    ),
    contact_verdict(v1, S, V0),
    verdict_kind(V, K), verdict_kind(V0, K0),
    assertion(K == K0).

test(plan_ahead_reuses_the_verdicts_plan, [cleanup(end_mission(p1))]) :-
    % the wall across the straight way: the verdict plans with the margin,
    % and plan_ahead takes that plan on the same tick (the one plan kept
    % in the store is it)
    wall_statics(Os),
    world_option(World),
    start_escape(p1, [World, static_obstacles(Os), plan_ahead(true)]),
    at(1.0, 2.0, 5.0, 2.0, [], At),
    step(p1, safe(east), 0, At, C0),
    C0 = command(_, false, goto_ball_500000, _, _, subgoal, Events),
    assertion(memberchk(event(plan_ahead, _), Events)),
    cognitive:mission_state_term(p1, state(_, _, plan([], Margin, 1.0, 2.0, 5.0, 2.0, route(_), true))),
    assertion(Margin =:= 0.08).

test(quiet_ticks_refute_the_meta_rules_they_skip, [cleanup(end_mission(q1))]) :-
    % on a quiet tick (quiet_tick/5) any_meta_rule/8 tries only the
    % meta-rules quiet_refutes/2 does not name: each one it names must
    % fail there, and raise nothing, or the decisions would change.  On
    % 3,000 random ticks, each a quiet one with one of its tests pushed
    % to the bound or past it (or none): the decision success or stop,
    % another mode, the other head of the agenda, another verdict, stale
    % at give_up_ticks, flat_ticks at one window or three, slow set, ahead
    % pending, the danger quadrants at surround_quadrants; the robot
    % sometimes near its goal or subgoal, with flips, static obstacles and
    % movers, so that a meta-rule the tests left unrefuted would fire.
    set_random(seed(16)),
    retractall(quiet_seen(_, _, _)),
    findall(N, clause(cognitive:meta_rule(N, _, _, _, _, _, _, _), _), Names0),
    list_to_set(Names0, Names),
    forall(between(1, 3000, _), quiet_tick_checked(Names)),
    % not vacuous: most ticks were quiet, in both modes, and most pushes
    % made them not quiet
    aggregate_all(count, quiet_seen(_, none, true), QuietPlain),
    aggregate_all(count, quiet_seen(_, _, false), NotQuiet),
    aggregate_all(count, ( quiet_seen(subgoal, _, true) ), QuietSubgoal),
    retractall(quiet_seen(_, _, _)),
    assertion(QuietPlain > 150),
    assertion(QuietSubgoal > 100),
    assertion(NotQuiet > 2000).

:- dynamic quiet_seen/3.

quiet_tick_checked(Names) :-
    world_option(World),
    random_member(GiveUp, [5, 450]),
    random_member(Window, [3, 24]),
    random_member(K, [1, 2, 3, 4]),
    random_member(Statics, [[], [o(3.0, 2.0, 0.09)], [o(2.2, 2.0, 0.09), o(3.0, 2.6, 0.09)]]),
    end_mission(q1),
    start_escape(q1, [World, static_obstacles(Statics), plan_ahead(true), give_up_ticks(GiveUp),
                      oscillation_window(Window), surround_quadrants(K)]),
    cognitive:mission_handle(q1, H),
    random_member(Mode0, [go, subgoal]),
    random_member(GX-GY, [5.0-2.0, 1.4-2.3, 3.3-2.0]),
    random_member(RX-RY, [1.0-2.0, 1.3-2.1, 3.2-2.2, 2.0-2.0]),
    SX is RX + 0.1, SY is RY + 0.05,
    (   Mode0 == go
    ->  Agenda0 = [goal(ball, goto_ball_500000)]
    ;   random_member(Agenda0, [[subgoal(SX, SY), goal(ball, goto_ball_500000)],
                                [subgoal(2.5, 3.0), subgoal(SX, SY), goal(ball, goto_ball_500000)],
                                [subgoal(GX, GY), goal(ball, goto_ball_500000)]])
    ),
    Stale0 is random(GiveUp), Flat0 is random(Window),
    random_member(Flips, [0, 1, 2, 3]),
    random_member(Ahead0, ['$unset', done]),
    random_member(Level, [0, 1, 2]),
    random_member(A0, [north, east, southwest, west]),
    Danger0 is random(K),
    random_member(Push, [none, none, success, stop, mode, agenda, unreachable, approach, unset,
                         stale, flat, stuck, slow, ahead, danger]),
    quiet_push(Push, A0, Mode0, Agenda0, clear, Stale0, Flat0, Ahead0, '$unset', Danger0,
               GiveUp, Window, K, A, Mode, Agenda, Verdict, Stale, Flat, Ahead, Slow, Danger),
    cognitive:set_mode(H, Mode),
    cognitive:set_agenda(H, Agenda),
    forall(member(C-V, [verdict-Verdict, stale-Stale, flat_ticks-Flat, flips-Flips, ahead-Ahead,
                        slow-Slow, level-Level]),
           cognitive:set_counter(H, C, V)),
    random_member(Zone, [safe, not_safe, victory, collision]),
    Percept = [robot(zone, Zone), target(quadrant, r1), obstacle(quadrant, r3),
               target(direction, east)],
    quiet_sensed(RX, RY, O1), quiet_sensed(RX, RY, O2),
    random_member(Sensed, [[], [O1], [O1, O2], [o(SX, SY, 0.09, 0.3, 0.0)]]),
    random_member(Closest, [static, moving]),
    random_member(Approaching, [true, false]),
    situation(0, [danger_quadrants(Danger), closest(Closest), approaching(Approaching),
                  robot(RX, RY), goal(GX, GY), obstacles(Sensed)], Situation),
    Decision = decision(A, goto_ball_500000, rule_17, 0.5),
    (   cognitive:quiet_tick(Mode, H, Situation, Decision, Candidates)
    ->  assertz(quiet_seen(Mode, Push, true)),
        forall(( member(N, Names), \+ memberchk(N, Candidates) ),
               assertion(\+ catch(cognitive:meta_rule(N, H, Percept, Situation, Mode, Decision, _, _),
                                  _, true)))
    ;   assertz(quiet_seen(Mode, Push, false))
    ).

quiet_sensed(RX, RY, o(X, Y, 0.09, VX, VY)) :-
    random(-0.6, 0.6, DX), random(-0.6, 0.6, DY),
    X is RX + DX, Y is RY + DY,
    random_member(VX-VY, [0.0-0.0, 0.0-0.0, 0.3-0.0, -0.2-0.25]).

%   quiet_push(+Push, +A0, +Mode0, +Agenda0, +Verdict0, +Stale0, +Flat0,
%              +Ahead0, +Slow0, +Danger0, +GiveUp, +Window, +K,
%              -A, -Mode, -Agenda, -Verdict, -Stale, -Flat, -Ahead, -Slow, -Danger)
%   One test of a quiet tick pushed to its bound or past it.
quiet_push(Push, A0, M0, G0, V0, St0, F0, Ah0, Sl0, D0, GiveUp, W, K,
           A, M, G, V, St, F, Ah, Sl, D) :-
    Def = v(A0, M0, G0, V0, St0, F0, Ah0, Sl0, D0),
    push_value(Push, Def, GiveUp, W, K, v(A, M, G, V, St, F, Ah, Sl, D)).

push_value(none, V, _, _, _, V).
push_value(success, v(_, M, G, V, St, F, Ah, Sl, D), _, _, _, v(success, M, G, V, St, F, Ah, Sl, D)).
push_value(stop, v(_, M, G, V, St, F, Ah, Sl, D), _, _, _, v(stop, M, G, V, St, F, Ah, Sl, D)).
push_value(mode, v(A, _, G, V, St, F, Ah, Sl, D), _, _, _, v(A, M, G, V, St, F, Ah, Sl, D)) :-
    random_member(M, [escape, wait, approach, detour(left, 0), detour(right, 10)]).
push_value(agenda, v(A, go, _, V, St, F, Ah, Sl, D), _, _, _,
           v(A, go, [subgoal(1.1, 2.0), goal(ball, goto_ball_500000)], V, St, F, Ah, Sl, D)) :- !.
push_value(agenda, v(A, subgoal, _, V, St, F, Ah, Sl, D), _, _, _,
           v(A, subgoal, [goal(ball, goto_ball_500000)], V, St, F, Ah, Sl, D)).
push_value(unreachable, v(A, M, G, _, St, F, Ah, Sl, D), _, _, _,
           v(A, M, G, unreachable('no route'), St, F, Ah, Sl, D)).
push_value(approach, v(A, M, G, _, St, F, Ah, Sl, D), _, _, _, v(A, M, G, approach, St, F, Ah, Sl, D)).
push_value(unset, v(A, M, G, _, St, F, Ah, Sl, D), _, _, _, v(A, M, G, '$unset', St, F, Ah, Sl, D)).
push_value(stale, v(A, M, G, V, _, F, Ah, Sl, D), GiveUp, _, _, v(A, M, G, V, St, F, Ah, Sl, D)) :-
    St is GiveUp + random(2).
push_value(flat, v(A, M, G, V, St, _, Ah, Sl, D), _, W, _, v(A, M, G, V, St, F, Ah, Sl, D)) :-
    F is W + random(2).
push_value(stuck, v(A, M, G, V, St, _, Ah, Sl, D), _, W, _, v(A, M, G, V, St, F, Ah, Sl, D)) :-
    F is 3 * W + random(2).
push_value(slow, v(A, M, G, V, St, F, Ah, _, D), _, _, _, v(A, M, G, V, St, F, Ah, true, D)).
push_value(ahead, v(A, M, G, V, St, F, _, Sl, D), _, _, _, v(A, M, G, V, St, F, pending, Sl, D)).
push_value(danger, v(A, M, G, V, St, F, Ah, Sl, _), _, _, K, v(A, M, G, V, St, F, Ah, Sl, D)) :-
    D is K + random(5 - K).

:- end_tests(cognitive_deliberation).

%   The deliberation's own quadrant and compass (cognitive:region/3,
%   cognitive:compass/3) on every axis and diagonal: the same answers as
%   qlkb.learning.abstraction (half-open quadrants: +x is r1, +y r2, -x
%   r3, -y r4, the origin r1; the origin's compass move is east).

:- begin_tests(cognitive_geometry).

test(compass_turn_is_compass_gap) :-
    % the table the move checks use has compass_gap/3's answer for each
    % of the 64 pairs of compass moves, and none for stop
    forall(( cognitive:compass_index(A, _), cognitive:compass_index(B, _) ),
           ( cognitive:compass_gap(A, B, G),
             assertion(cognitive:compass_turn(A, B, G)) )),
    aggregate_all(count, cognitive:compass_turn(_, _, _), N),
    assertion(N == 64),
    assertion(\+ cognitive:compass_turn(stop, _, _)).

test(moves_are_move_vector_order) :-
    % the move checks (the re-aim, the final step, the shield's veto)
    % walk moves/1 instead of backtracking into move_vector/3: the same
    % candidates in the same order, so the same ties break the same way
    cognitive:moves(Moves),
    findall(M, cognitive:move_vector(M, _, _), Vs),
    assertion(Moves == Vs).

test(region_on_axes_and_diagonals, Rs == [r1, r1, r2, r2, r3, r3, r4, r4, r1]) :-
    findall(R, ( member(DX-DY, [1-0, 1-1, 0-1, (-1)-1, (-1)-0, (-1)-(-1), 0-(-1), 1-(-1), 0-0]),
                 cognitive:region(DX, DY, R) ), Rs).

test(compass_on_axes_and_diagonals,
     Ds == [east, northeast, north, northwest, west, southwest, south, southeast, east]) :-
    findall(D, ( member(DX-DY, [1-0, 1-1, 0-1, (-1)-1, (-1)-0, (-1)-(-1), 0-(-1), 1-(-1), 0-0]),
                 cognitive:compass(DX, DY, D) ), Ds).

test(sector8_on_axes_diagonals_and_between,
     Ss == [s1, s1, s2, s2, s3, s3, s4, s4, s5, s5, s6, s6, s7, s7, s8, s8, s1]) :-
    % each half-axis and diagonal starts its sector (half-open, counter-
    % clockwise from east), as qlkb.learning.abstraction.sector8; the
    % vector after it (angle + 22.5 degrees) is in the same sector
    findall(S, ( member(DX-DY, [1-0, 2-1, 1-1, 1-2, 0-1, (-1)-2, (-1)-1, (-2)-1, (-1)-0, (-2)-(-1),
                                (-1)-(-1), (-1)-(-2), 0-(-1), 1-(-2), 1-(-1), 2-(-1), 0-0]),
                 cognitive:sector8(DX, DY, S) ), Ss).

test(subgoal_percept_of_an_eight_sector_kb, [cleanup(end_mission(t1))]) :-
    % a percept with target(sector, S): towards a subgoal the sector is
    % the subgoal's (north-west of the robot: s4), the quadrant fact is
    % not added, and the direction is the subgoal's
    start_world(t1, [], []),
    mission_goals(t1, Goals),
    cognitive:set_agenda(t1, [subgoal(0.5, 2.5)|Goals]),
    at(1.0, 2.0, 5.0, 2.0, [], At),
    situation(0, At, S),
    P0 = [robot(zone, safe), target(sector, s1), obstacle(sector, s5), target(direction, east)],
    cognitive:target_percept(t1, P0, S, P),
    assertion(P == [robot(zone, safe), target(sector, s4), obstacle(sector, s5), target(direction, northwest)]).

test(planner_heap_pops_what_library_heaps_pops) :-
    % the planner's open set (heap_add/4, heap_pairing/2) is library(heaps)'
    % pairing heap written out: on random sequences of adds and pops, with
    % many equal priorities (ties decide which of two equal routes A* takes),
    % it gives the same keys in the same order
    set_random(seed(7)),
    forall(between(1, 200, _),
           ( random_between(1, 60, N),
             findall(Op, ( between(1, N, _), random_op(Op) ), Ops),
             heap_run_lib(Ops, Lib),
             heap_run_own(Ops, Own),
             assertion(Own == Lib) )).

random_op(Op) :-
    random_between(0, 3, R),
    (   R == 0
    ->  Op = pop
    ;   random_between(0, 5, P0), P is P0 / 2.0,
        random_between(1, 1000, K),
        Op = add(P, K)
    ).

heap_run_lib(Ops, Out) :-
    empty_heap(H0),
    foldl(lib_op, Ops, H0-Out, _-[]).

lib_op(add(P, K), H0-O, H-O) :- add_to_heap(H0, P, K, H).
lib_op(pop, H0-O0, H-O) :-
    (   get_from_heap(H0, _, K, H)
    ->  O0 = [K|O]
    ;   H = H0, O0 = [empty|O]
    ).

heap_run_own(Ops, Out) :-
    foldl(own_op, Ops, nil-Out, _-[]).

own_op(add(P, K), H0-O, H-O) :- cognitive:heap_add(H0, P, K, H).
own_op(pop, H0-O0, H-O) :-
    (   H0 = t(K, _, Sub)
    ->  cognitive:heap_pairing(Sub, H),
        O0 = [K|O]
    ;   H = H0, O0 = [empty|O]
    ).

test(planner_search_finds_the_reference_searchs_paths) :-
    % the planner's A* (astar/4: a frame of blocked cells round the box
    % instead of bounds tests, the g in the cells' marks, the heuristic
    % from a table, the open set library(heaps)' pairing heap written out)
    % is the search it replaced, kept below as ref_astar/12: on 300
    % random grids (shapes, boxes, cell sizes, obstacles from none to
    % dense, so equal routes and no route at all), the same path, or no
    % path in both, and every cell of the box left in the same state:
    % never reached, closed, or open with the same g (the same float),
    % with the same parent (the cells closed when the goal is popped, and
    % the parents, depend on the order of every pop)
    set_random(seed(11)),
    forall(between(1, 300, _),
           ( random_search_world(Res, I0, I1, J0, J1, NX, Blocked, Start, Goal),
             cognitive:new_grid(Res, I0, I1, J0, J1, G),
             forall(member(c(I, J), Blocked), block_cell(G, I, J)),
             ref_grid(NX, I0, I1, J0, J1, Blocked, B),
             (   cognitive:astar_search(G, Start, Goal, SK, GK, Ps),
                 cognitive:path_cells(GK, SK, Ps, G, [], Cells0)
             ->  Cells = Cells0
             ;   Cells = none
             ),
             (   ref_astar(NX, I0, I1, J0, J1, B, Res, Start, Goal, Ref, Gs, RPs)
             ->  true
             ;   Ref = none
             ),
             assertion(Cells == Ref),
             (   Ref \== none
             ->  search_states(G, Ps, I0, I1, J0, J1, States),
                 ref_states(NX, B, Gs, RPs, I0, I1, J0, J1, RefStates),
                 assertion(States == RefStates)
             ;   true
             ) )).

%   search_states(+Grid, +Parents, +I0, +I1, +J0, +J1, -States): each
%   cell of the box after the search: free (never reached), obstacle,
%   open(G, Parent) or closed(Parent), Parent a cell c(I, J).
search_states(G, Ps, I0, I1, J0, J1, States) :-
    arg(8, G, B),
    findall(S, ( between(J0, J1, J), between(I0, I1, I),
                 cognitive:cell_key(G, I, J, K), arg(K, B, V), arg(K, Ps, P),
                 (   var(P) -> PC = none ; cognitive:key_cell(G, P, PI, PJ), PC = c(PI, PJ) ),
                 (   var(V) -> S = free
                 ;   V == 1 -> S = obstacle
                 ;   V == 2 -> S = closed(PC)
                 ;   S = open(V, PC)
                 ) ),
            States).

ref_states(NX, B, Gs, Ps, I0, I1, J0, J1, States) :-
    findall(S, ( between(J0, J1, J), between(I0, I1, I),
                 K is J * NX + I + 1, arg(K, B, V), arg(K, Gs, GV), arg(K, Ps, P),
                 (   var(P) -> PC = none ; PI is (P - 1) mod NX, PJ is (P - 1) // NX, PC = c(PI, PJ) ),
                 (   V == 1 -> S = obstacle
                 ;   V == 2 -> S = closed(PC)
                 ;   var(GV) -> S = free
                 ;   S = open(GV, PC)
                 ) ),
            States).

test(planner_marks_the_cells_within_each_disc) :-
    % mark_discs/4 (rows' and columns' squares computed once, marks bound)
    % marks exactly the box's cells whose centre is closer than
    % Ro + R + Margin to a disc's centre, as the test of each cell,
    % CX * CX + CY * CY < C * C, would, and no cell outside the box
    set_random(seed(5)),
    forall(between(1, 100, _),
           ( random_member(Res, [0.1, 0.05, 0.2]),
             random_between(0, 2, I0), random_between(5, 20, I1),
             random_between(0, 2, J0), random_between(5, 20, J1),
             findall(o(X, Y, Ro),
                     ( between(1, 3, _), random(0.0, 2.5, X), random(0.0, 2.5, Y),
                       random(0.0, 0.4, Ro) ),
                     Os),
             cognitive:new_grid(Res, I0, I1, J0, J1, G),
             cognitive:mark_discs(Os, G, 0.09, 0.08),
             forall(( between(I0, I1, I), between(J0, J1, J) ),
                    ( (   member(o(X, Y, Ro), Os),
                          C is Ro + 0.09 + 0.08,
                          CX is (I + 0.5) * Res - X, CY is (J + 0.5) * Res - Y,
                          CX * CX + CY * CY < C * C
                      ->  Expected = blocked
                      ;   Expected = free
                      ),
                      (   cognitive:cell_free(G, I, J) -> Got = free ; Got = blocked ),
                      assertion(Got == Expected) )),
             IOut is I1 + 1, JOut is J1 + 1,
             assertion(\+ cognitive:cell_free(G, IOut, J0)),
             assertion(\+ cognitive:cell_free(G, I0, JOut)) )).

%   random_search_world(-Res, -I0, -I1, -J0, -J1, -NX, -Blocked, -Start, -Goal):
%   a random grid NX cells wide, its box I0..I1 x J0..J1, the blocked
%   cells of the box, and two free cells of it.
random_search_world(Res, I0, I1, J0, J1, NX, Blocked, Start, Goal) :-
    repeat,
    random_member(Res, [0.1, 0.05, 0.2, 0.15]),
    random_between(3, 24, NX), random_between(3, 24, NY),
    random_between(0, 2, I0), random_between(0, 2, DI), I1 is NX - 1 - DI,
    random_between(0, 2, J0), random_between(0, 2, DJ), J1 is NY - 1 - DJ,
    random_member(P, [0.0, 0.05, 0.15, 0.3, 0.45]),
    findall(c(I, J), ( between(I0, I1, I), between(J0, J1, J), maybe(P) ), Blocked),
    findall(c(I, J), ( between(I0, I1, I), between(J0, J1, J), \+ memberchk(c(I, J), Blocked) ), Free),
    Free \== [],                        % else another
    !,
    random_member(Start, Free), random_member(Goal, Free).

%   The reference: the planner's A* as it was before the search was
%   rewritten for speed (the cells K = J * NX + I + 1 of the whole
%   grid, Blocked's marks unbound, 1 an obstacle's, 2 closed, the g and
%   the parents in terms of their own, the bounds tested and the
%   heuristic computed for each neighbour), with library(heaps).

ref_grid(NX, _, I1, _, J1, Blocked, B) :-
    N is NX * (J1 + 3),
    functor(B, cells, N),
    forall(member(c(I, J), Blocked),
           ( K is J * NX + I + 1, nb_setarg(K, B, 1) )),
    I1 < NX.

ref_astar(NX, I0, I1, J0, J1, B, Res, c(SI, SJ), c(GI, GJ), Cells, Gs, Ps) :-
    functor(B, _, N),
    functor(Gs, g, N), functor(Ps, p, N),
    SK is SJ * NX + SI + 1, GK is GJ * NX + GI + 1,
    nb_setarg(SK, Gs, 0.0),
    ref_heuristic(GI, GJ, Res, SI, SJ, H0),
    empty_heap(E), add_to_heap(E, H0, SK, Heap),
    Ctx = ctx(NX, I0, I1, J0, J1, B, Gs, Ps, GI, GJ, Res),
    ref_loop(Heap, Ctx, GK),
    ref_path(GK, SK, Ps, NX, [], Cells).

ref_loop(Heap0, Ctx, GK) :-
    get_from_heap(Heap0, _, K, Heap1),
    Ctx = ctx(NX, _, _, _, _, B, Gs, _, _, _, _),
    (   K =:= GK
    ->  true
    ;   arg(K, B, C), nonvar(C)
    ->  ref_loop(Heap1, Ctx, GK)
    ;   nb_setarg(K, B, 2),
        arg(K, Gs, G),
        I is (K - 1) mod NX, J is (K - 1) // NX,
        foldl(ref_relax(Ctx, K, I, J, G),
              [1-0, (-1)-0, 0-1, 0-(-1), 1-1, 1-(-1), (-1)-1, (-1)-(-1)],
              Heap1, Heap2),
        ref_loop(Heap2, Ctx, GK)
    ).

ref_relax(ctx(NX, I0, I1, J0, J1, B, Gs, Ps, GI, GJ, Res), K, I, J, G, DI-DJ, H0, H) :-
    NI is I + DI, NJ is J + DJ,
    (   NI >= I0, NI =< I1, NJ >= J0, NJ =< J1,
        NK is NJ * NX + NI + 1,
        arg(NK, B, V), var(V),
        (   ( DI =:= 0 ; DJ =:= 0 )
        ->  NG is G + 1.0 * Res
        ;   KA is J * NX + NI + 1, arg(KA, B, VA), VA \== 1,
            KB is NJ * NX + I + 1, arg(KB, B, VB), VB \== 1,
            NG is G + 1.4142135623730951 * Res
        ),
        arg(NK, Gs, Old),
        (   var(Old)
        ->  true
        ;   NG < Old
        )
    ->  nb_setarg(NK, Gs, NG),
        nb_setarg(NK, Ps, K),
        ref_heuristic(GI, GJ, Res, NI, NJ, HN),
        F is NG + HN,
        add_to_heap(H0, F, NK, H)
    ;   H = H0
    ).

%   The reference's heuristic: the planner's (heuristic/6, the octile
%   distance made a millionth larger to break ties towards the goal), or
%   with b_setval(ref_tie_factor, 1.0) the plain octile distance, with
%   which the reference is the textbook A* and its path a shortest one.
ref_heuristic(GI, GJ, Res, I, J, H) :-
    DX is abs(I - GI), DY is abs(J - GJ),
    (   nb_current(ref_tie_factor, F)
    ->  true
    ;   F = 1.000001
    ),
    H is Res * (max(DX, DY) + 0.41421356237309503 * min(DX, DY)) * F.

test(planner_search_finds_shortest_paths) :-
    % the planner's heuristic breaks ties towards the goal by making the
    % octile distance a millionth larger, which a plain A* would not:
    % on 300 random grids its path is as short as the textbook A*'s (the
    % reference with the plain octile distance), to a nanometre, or
    % neither finds one
    set_random(seed(12)),
    forall(between(1, 300, _),
           ( random_search_world(Res, I0, I1, J0, J1, NX, Blocked, Start, Goal),
             cognitive:new_grid(Res, I0, I1, J0, J1, G),
             forall(member(c(I, J), Blocked), block_cell(G, I, J)),
             ref_grid(NX, I0, I1, J0, J1, Blocked, B),
             (   cognitive:astar(G, Start, Goal, Cells)
             ->  path_length(Cells, Res, Len)
             ;   Len = none
             ),
             b_setval(ref_tie_factor, 1.0),
             (   ref_astar(NX, I0, I1, J0, J1, B, Res, Start, Goal, Ref, _, _)
             ->  path_length(Ref, Res, RefLen)
             ;   RefLen = none
             ),
             nb_delete(ref_tie_factor),
             (   RefLen == none
             ->  assertion(Len == none)
             ;   assertion(number(Len)),
                 assertion(abs(Len - RefLen) < 1.0e-9)
             ) )).

%   path_length(+Cells, +Res, -Length): the length of a path of cells
%   c(I, J), each step Res or Res * sqrt(2).
path_length([_], _, 0.0).
path_length([c(I0, J0), c(I1, J1)|Cs], Res, L) :-
    path_length([c(I1, J1)|Cs], Res, L0),
    (   ( I0 =:= I1 ; J0 =:= J1 )
    ->  L is L0 + Res
    ;   L is L0 + sqrt(2) * Res
    ).

test(free_cell_near_is_the_nearest_free_cell) :-
    % free_cell_near/5: the point's own cell if free, else of the free
    % cells whose centre lies within the radius the nearest, the first in
    % column-then-row order of those equally near (a stable sort by
    % distance of them all, as it was written before its loops), or none;
    % on 1,000 random grids and points, in the box, near its edges and
    % off it, a third of them at a cell's centre and a third at a cell's
    % corner with cells of a binary size, where cells equally near are
    % many (so that the first of them is tested)
    set_random(seed(13)),
    forall(between(1, 1000, _),
           ( random_search_world(_, I0, I1, J0, J1, _, Blocked, _, _),
             random_member(Res, [0.1, 0.15, 0.25, 0.5, 0.125]),
             cognitive:new_grid(Res, I0, I1, J0, J1, G),
             forall(member(c(I, J), Blocked), block_cell(G, I, J)),
             IT is I1 + 2, JT is J1 + 2,
             random_between(-2, IT, PI), random_between(-2, JT, PJ),
             random_member(At, [anywhere, centre, corner]),
             (   At == centre
             ->  X is (PI + 0.5) * Res, Y is (PJ + 0.5) * Res
             ;   At == corner
             ->  X is PI * Res, Y is PJ * Res
             ;   random(0.0, 1.0, FX), random(0.0, 1.0, FY),
                 X is (PI + FX) * Res, Y is (PJ + FY) * Res
             ),
             random_member(RC, [0.0, 1.0, 1.5, 2.5, 5.0, 6.0]),
             Radius is RC * Res,
             (   cognitive:free_cell_near(G, X, Y, Radius, Cell)
             ->  true
             ;   Cell = none
             ),
             ref_free_cell_near(G, X, Y, Radius, Ref),
             assertion(Cell == Ref) )).

ref_free_cell_near(G, X, Y, Radius, Cell) :-
    G = grid(_, _, Res, _, _, _, _, _),
    I00 is floor(X / Res), J00 is floor(Y / Res),
    (   cognitive:cell_free(G, I00, J00)
    ->  Cell = c(I00, J00)
    ;   Rc is ceiling(Radius / Res), NRc is -Rc,
        findall(D-c(CI, CJ),
                ( between(NRc, Rc, DI), between(NRc, Rc, DJ),
                  CI is I00 + DI, CJ is J00 + DJ,
                  cognitive:cell_free(G, CI, CJ),
                  CX is (CI + 0.5) * Res, CY is (CJ + 0.5) * Res,
                  D is sqrt((CX - X) * (CX - X) + (CY - Y) * (CY - Y)), D =< Radius ),
                Near),
        (   keysort(Near, [_-Cell|_])
        ->  true
        ;   Cell = none
        )
    ).

ref_path(K, SK, _, NX, Acc, [c(I, J)|Acc]) :-
    K =:= SK,
    !,
    I is (K - 1) mod NX, J is (K - 1) // NX.
ref_path(K, SK, Ps, NX, Acc, Cells) :-
    I is (K - 1) mod NX, J is (K - 1) // NX,
    arg(K, Ps, P),
    ref_path(P, SK, Ps, NX, [c(I, J)|Acc], Cells).

test(reaim_picks_the_first_of_all_candidates_sorted) :-
    % the re-aim computes the gaps of a level of candidates only when no
    % move of the levels before keeps the band (reaim_pick/4): the same
    % move as the first of every candidate, keyed k(Level, -Gap) and
    % keysorted (ref_reaim_keyed/6, as it was written before), or none in
    % both; on 3,000 random robots, sensed obstacles (static and moving,
    % some near), goal directions, bands, and robots against a wall, a
    % third of them with the obstacles in pairs mirrored across the goal's
    % direction (so that two moves of a level tie on their gap, exactly)
    set_random(seed(14)),
    forall(between(1, 3000, _),
           ( random_move_world(RX, RY, Os, Kind),
             (   Kind == mirrored
             ->  random_member(D0, [north, south])
             ;   random_member(D0, [north, northeast, east, southeast, south, southwest, west, northwest])
             ),
             random_member(H, [0.5, 1.0, 2.0]),
             random_member(Band, [0.0, 0.03, 0.07, 0.15]),
             Ctx = shield_context(RX, RY, Os, 6.05, 4.05, 0.09, 0.5, 0.1, H, 0.03),
             random_between(2, 4, Gap),
             (   cognitive:reaim_levels(D0, Levels),
                 cognitive:reaim_pick(Levels, Ctx, Band, D)
             ->  true
             ;   D = none
             ),
             cognitive:moves(Moves),
             ref_reaim_keyed(Moves, Ctx, D0, Gap, Band, Keyed),
             (   keysort(Keyed, [_-Ref|_])
             ->  true
             ;   Ref = none
             ),
             assertion(D == Ref) )).

%   random_move_world(-RX, -RY, -Os, -Kind): a robot and its sensed
%   obstacles for the move checks' tests: a third of the time (Kind
%   `mirrored`) the robot at (2.0, 2.0) among pairs of obstacles mirrored
%   across x = 2.0, and half of those with one on that axis, ahead or
%   behind, so that the moves either side of north or south tie on their
%   gap exactly and the level before them may be blocked; else (Kind
%   `random`) a robot in the field or against a wall among one to six
%   obstacles, at rest or moving, near it.
random_move_world(RX, RY, Os, Kind) :-
    (   maybe(0.33)
    ->  Kind = mirrored,
        RX = 2.0, RY = 2.0,
        random_between(1, 3, N2),
        length(Os0, N2),
        maplist(random_mirrored, Os0, Pairs),
        append(Pairs, Os1),
        (   maybe(0.5)
        ->  random_member(AY, [2.25, 1.75]),
            Os = [o(2.0, AY, 0.125, 0.0, 0.0)|Os1]
        ;   Os = Os1
        )
    ;   Kind = random,
        random_member(RX, [0.09, 0.5, 1.7, 3.0, 5.96]),
        random_member(RY, [0.09, 0.8, 2.0, 3.96]),
        random_between(1, 6, N),
        length(Os, N),
        maplist(random_sensed(RX, RY), Os)
    ).

%   random_mirrored(-O, -Pair): two sensed obstacles near (2.0, 2.0), the
%   second the first mirrored across x = 2.0, on binary fractions (so the
%   mirror's offsets are the first's negated, exactly).
random_mirrored(_, [o(X1, Y, 0.125, VX, VY), o(X2, Y, 0.125, NVX, VY)]) :-
    random_member(DX, [0.25, 0.375, 0.5]), random_member(DY, [-0.25, 0.0, 0.25, 0.5]),
    X1 is 2.0 + DX, X2 is 2.0 - DX, Y is 2.0 + DY,
    random_member(VX-VY, [0.0-0.0, 0.25-0.0, 0.0-(-0.25), 0.125-0.25]),
    NVX is -VX.

test(shield_picks_the_first_of_all_candidates_sorted) :-
    % the shield's replacement for a vetoed move computes the gaps of a
    % level of candidates only when no level before has a safe move
    % (shield_pick/6): the same move and gap as the first of every
    % candidate ranked as before (ref_shield_ranked/4, keysorted); on
    % 3,000 random contexts as the re-aim's test's (mirrored obstacles
    % and exact ties among them), every vetoed move and stop, margins
    % from none to more than any gap
    set_random(seed(15)),
    forall(between(1, 3000, _),
           ( random_move_world(RX, RY, Os, Kind),
             (   Kind == mirrored
             ->  random_member(A, [north, south, stop])
             ;   random_member(A, [north, northeast, east, southeast, south, southwest, west, northwest, stop])
             ),
             random_member(H, [0.5, 1.0, 2.0]),
             random_member(M, [0.0, 0.03, 0.07, 0.15, 0.6]),
             Ctx = shield_context(RX, RY, Os, 6.05, 4.05, 0.09, 0.5, 0.1, H, M),
             cognitive:shield_levels(A, Levels),
             cognitive:shield_pick(Levels, Ctx, M, none, Move, Gap),
             cognitive:moves(Moves),
             ref_shield_ranked(Moves, Ctx, A, Ranked),
             keysort(Ranked, [_-(Ref-RefGap)|_]),
             assertion(Move-Gap == Ref-RefGap) )).

%   The shield's candidates as they were ranked before shield_pick/6:
%   Key-(Mv-Gap) for each Mv of Moves but the vetoed A, in their order,
%   Key k(Safe ? 0 : 1, Steps off A (0 for A = stop or an unsafe move, 2
%   for stop), -Gap).
ref_shield_ranked([], _, _, []).
ref_shield_ranked([Mv|Mvs], Ctx, A, Pairs) :-
    (   Mv \== A,
        cognitive:shield_gap(Ctx, Mv, S, G)
    ->  ref_rank(A, Mv, S, G, K),
        Pairs = [K-(Mv-G)|Pairs1]
    ;   Pairs = Pairs1
    ),
    ref_shield_ranked(Mvs, Ctx, A, Pairs1).

ref_rank(A, Mv, Safe, G, k(S, D, NG)) :-
    ( Safe == true -> S = 0 ; S = 1 ),
    (   ( S =:= 1 ; A == stop )
    ->  D = 0
    ;   Mv == stop
    ->  D = 2
    ;   cognitive:compass_turn(A, Mv, D)
    ),
    NG is -G.

random_sensed(RX, RY, o(X, Y, 0.09, VX, VY)) :-
    random(-0.6, 0.6, DX), random(-0.6, 0.6, DY),
    X is RX + DX, Y is RY + DY,
    (   maybe(0.5)
    ->  VX = 0.0, VY = 0.0
    ;   random(-0.5, 0.5, VX), random(-0.5, 0.5, VY)
    ).

%   The re-aim's candidates as they were ranked before reaim_pick/4:
%   K-Mv for each Mv of Moves, in their order, that keeps Band of surface
%   gap (G) and is stop (K = k(1.5, -G)) or a move within 90 degrees of D0
%   and not further off it than Gap compass steps, not into a wall the
%   robot touches (K = k(Steps off D0, -G)).
ref_reaim_keyed([], _, _, _, _, []).
ref_reaim_keyed([Mv|Mvs], Ctx, D0, Gap, Band, Keyed) :-
    (   cognitive:move_vector(Mv, UX0, UY0),
        (   Mv == stop
        ->  K0 = 1.5
        ;   cognitive:compass_turn(Mv, D0, K0), K0 =< Gap, K0 =< 2
        ),
        cognitive:clip_move(Ctx, UX0, UY0, UX, UY),
        UX =:= UX0, UY =:= UY0,
        cognitive:vector_gap(Ctx, UX, UY, _, G),
        G >= Band
    ->  NG is -G,
        Keyed = [k(K0, NG)-Mv|Keyed1]
    ;   Keyed = Keyed1
    ),
    ref_reaim_keyed(Mvs, Ctx, D0, Gap, Band, Keyed1).

test(line_tests_skip_only_what_the_exact_test_clears) :-
    % line_clear/6 and the string pulling's bands_clear/8 leave out the
    % exact segment test for an obstacle farther from the segment's line
    % than its band and a micrometre (near_line/8), and bands_clear/8 for
    % one whose band's box lies beyond both ends of the segment on an
    % axis: the same answer as the exact test alone, here on 3,000 random
    % segments (some of them points) against obstacles placed at random,
    % at the band's very edge seen from the segment's line, and off an
    % end along an axis, within some nanometres either side of the band
    % (a prefilter a nanometre too eager fails here)
    set_random(seed(20261215)),
    forall(between(1, 3000, _),
           ( random_segment(AX, AY, BX, BY),
             random_between(1, 4, N),
             length(Os, N),
             maplist(random_obstacle(AX, AY, BX, BY), Os),
             random_member(Clear, [0.0, 0.03, 0.09, 0.12]),
             (   exact_line_clear(AX, AY, BX, BY, Os, Clear)
             ->  assertion(cognitive:line_clear(AX, AY, BX, BY, Os, Clear)),
                 cognitive:bands(Os, Clear, Bs),
                 DX is BX - AX, DY is BY - AY, L2 is DX * DX + DY * DY,
                 assertion(cognitive:bands_clear(Bs, AX, AY, BX, BY, DX, DY, L2))
             ;   assertion(\+ cognitive:line_clear(AX, AY, BX, BY, Os, Clear)),
                 cognitive:bands(Os, Clear, Bs),
                 DX is BX - AX, DY is BY - AY, L2 is DX * DX + DY * DY,
                 assertion(\+ cognitive:bands_clear(Bs, AX, AY, BX, BY, DX, DY, L2))
             ) )).

random_segment(AX, AY, BX, BY) :-
    AX is random_float * 6, AY is random_float * 4,
    (   maybe(0.05)
    ->  BX = AX, BY = AY                    % a point
    ;   BX is random_float * 6, BY is random_float * 4
    ).

%   An obstacle anywhere, or off a random point of the segment, at its
%   band's edge from the line (0.09 being the largest Clear but one, and
%   the band R + Clear judged with each Clear alike only at random).

random_obstacle(AX, AY, BX, BY, o(X, Y, R)) :-
    R is 0.1 + random_float * 0.3,
    (   maybe(0.4)
    ->  X is random_float * 6, Y is random_float * 4
    ;   maybe(0.35)                     % off an end along an axis, at the band's edge: the box's test
    ->  random_member(PX-PY, [AX-AY, BX-BY]),
        random_member(Clear, [0.0, 0.03, 0.09, 0.12]),
        random_member(E, [-1.0e-9, -5.0e-10, 0.0, 5.0e-10, 1.0e-9, 1.0e-6, 2.0e-6, 0.01]),
        Off is R + Clear + E,
        random_member(SX-SY, [1-0, (-1)-0, 0-1, 0-(-1)]),
        random(-0.3, 0.3, Along),
        (   SY =:= 0
        ->  X is PX + SX * Off, Y is PY + Along * Off
        ;   X is PX + Along * Off, Y is PY + SY * Off
        )
    ;   T is random_float, random_member(Clear, [0.0, 0.03, 0.09, 0.12]),
        (   maybe(0.3)
        ->  E is (random_float - 0.5) * 2.0e-8
        ;   random_member(E, [-1.0e-9, -5.0e-10, 0.0, 5.0e-10, 1.0e-9, 1.0e-6, 0.01])
        ),
        DX is BX - AX, DY is BY - AY, L is sqrt(DX * DX + DY * DY),
        (   L =:= 0
        ->  NX = 0.0, NY = 1.0
        ;   NX is -DY / L, NY is DX / L
        ),
        Off is R + Clear + E,
        X is AX + T * DX + Off * NX, Y is AY + T * DY + Off * NY
    ).

%   The exact test alone (line_clear/6 before the line's prefilter).

exact_line_clear(AX, AY, BX, BY, Os, Clear) :-
    DX is BX - AX, DY is BY - AY,
    L2 is DX * DX + DY * DY,
    \+ ( member(o(X, Y, R), Os),
         cognitive:segment_gap2(AX, AY, DX, DY, L2, X, Y, D2),
         D2 < (R + Clear) * (R + Clear)
       ).

:- end_tests(cognitive_geometry).


                 /*******************************
                 *    BOUNDARIES (MUTATION)     *
                 *******************************/

%   Both sides of the comparisons of the deliberation that whole ticks
%   do not reach (docs/testing.md, "Surviving mutants, explained"):
%   the cognitive level's own predicates called with hand-worked
%   inputs.  The F180 world of world_option/1 throughout: robot radius
%   0.09, one move 0.05 m a tick of 0.1 s, zones 0.10, 0.25, 0.50.

%   An empty 10 x 10 grid of 0.1 m cells, every cell inside the field.
empty_grid(G) :-
    cognitive:new_grid(0.1, 0, 9, 0, 9, G).

%   block_cell(+Grid, +I, +J): cell (I, J) marked as an obstacle's.
block_cell(G, I, J) :-
    cognitive:cell_key(G, I, J, K),
    arg(8, G, B),
    nb_setarg(K, B, 1).

points_close([], []).
points_close([p(X, Y)|Ps], [p(X0, Y0)|Qs]) :-
    approx(X, X0), approx(Y, Y0),
    points_close(Ps, Qs).

%   A mission in the world whose agenda starts with subgoal(SX, SY).
start_with_subgoal(Agent, Statics, SX, SY) :-
    start_world(Agent, Statics, []),
    cognitive:agenda(Agent, Goals),
    cognitive:set_agenda(Agent, [subgoal(SX, SY)|Goals]).

%   east_gap(+Obstacle, -Gap): obstacle_gap/10 of the robot at (1, 2)
%   moving east at 0.5 m/s, tick 0.1 s, horizon 0.6 s.
east_gap(O, G) :-
    cognitive:obstacle_gap(1.0, 2.0, 0.5, 0.0, 0.09, 0.1, 0.6, O, 1.0e9, G).

%   subgoal_blocked(+Agent, +Sensed, +Mode, -NewMode): the meta-rule
%   fires with the robot at (1, 2), the goal at (5, 2).
subgoal_blocked(Agent, Sensed, Mode, NewMode) :-
    at(1.0, 2.0, 5.0, 2.0, Sensed, S),
    cognitive:meta_rule(subgoal_blocked, Agent, [], S, Mode, none, NewMode, _).

%   budget_stall(+Agent, +Stale, -Mode): the answer to a stall after the
%   plan budget is spent, Stale ticks without a step closer to the goal.
budget_stall(Agent, Stale, Mode) :-
    setting_of(Agent, plan, plan(_, _, _, Budget)),
    cognitive:set_counter(Agent, level, 1),
    cognitive:set_counter(Agent, plans, Budget),
    cognitive:set_counter(Agent, stale, Stale),
    at(1.0, 2.0, 5.0, 2.0, [], At),
    situation(0, At, S),
    percept(safe(east), P),
    cognitive:stall_response(Agent, P, S, goto_ball_500000, Mode, _).

setting_of(Agent, Key, Value) :-
    cognitive:setting(Agent, Key, Value).

%   oscillate(+Agent, +At, -C4): ticks 1-4 oscillating east without
%   progress (an oscillation window of 4 ends in a stall).
oscillate(Agent, At, C4) :-
    forall(between(1, 3, T),
           ( oscillating(east, T, Spec, Over),
             append(Over, At, Over1),
             step(Agent, Spec, T, Over1, _)
           )),
    oscillating(east, 4, Spec4, Over4),
    append(Over4, At, Over4a),
    step(Agent, Spec4, 4, Over4a, C4).

:- begin_tests(cognitive_boundaries, [setup(unit_setup), cleanup(unit_cleanup)]).

test(escape_kb_must_be_an_atom, [error(type_error(atom, 42))]) :-
    start(t1, [escape_kb(42)]).

test(victory_point_beyond_the_goal_from_the_obstacle) :-
    % goal (3, 2), obstacle (3.2, 2): the goal (0.2 m) and the victory
    % zone's east points (0.105 m) are within the collision band (0.25),
    % the west point at 0.95 rad_vz (0.295 m) is not
    assertion(cognitive:victory_point(3.0, 2.0, 0.1, 6.05, 4.05, 0.09, 0.09, 0.25, [o(3.2, 2.0, 0.09)])),
    assertion(\+ cognitive:victory_point(3.0, 2.0, 0.1, 6.05, 4.05, 0.09, 0.09, 0.25, [o(3.05, 2.0, 0.09)])).

test(in_band_at_exactly_the_collision_band) :-
    % the band of an obstacle of the trained radius is rad_col round its centre
    assertion(cognitive:in_band(3.25, 2.0, 0.09, 0.25, [o(3.0, 2.0, 0.09)])),
    assertion(\+ cognitive:in_band(3.26, 2.0, 0.09, 0.25, [o(3.0, 2.0, 0.09)])).

test(holds_robot_within_its_zone_only) :-
    assertion(cognitive:holds_robot(1.0, 2.0, 0.41, o(1.3, 2.0, 0.09))),
    assertion(\+ cognitive:holds_robot(1.0, 2.0, 0.41, o(1.6, 2.0, 0.09))).

test(wall_clip_at_each_wall_and_just_off_it) :-
    Lo is 0.09 + 1.0e-6, Off is 0.09 + 2.0e-6, Hi is 6.05 - 0.09 - 1.0e-6,
    findall(U, ( member(U0-P, [(-1.0)-0.09, (-1.0)-Lo, (-1.0)-Off, 1.0-0.09, 1.0-Hi, 1.0-5.0, (-1.0)-5.96]),
                 cognitive:wall_clip(U0, P, 0.09, 6.05, U) ), Us),
    assertion(Us == [0.0, 0.0, -1.0, 1.0, 0.0, 1.0, -1.0]).

test(obstacle_gap_of_static_and_moving_obstacles) :-
    % the robot at (1, 2) moving east at 0.5 m/s, horizon 0.6 s
    % a static obstacle 0.5 m east: after one tick, 0.45 - 0.18
    east_gap(o(1.5, 2.0, 0.09, 0.0, 0.0), G1), assertion(approx(G1, 0.27)),
    % the same, coming west at 0.5 m/s: closest at 0.5 s, contact (-0.18)
    east_gap(o(1.5, 2.0, 0.09, -0.5, 0.0), G2), assertion(approx(G2, -0.18)),
    % 0.5 m north, going north at 1 m/s: relative motion (-0.5, 1) moves
    % it away at once, so the gap is the one after a tick
    east_gap(o(1.0, 2.5, 0.09, 0.0, 1.0), G3), G3x is sqrt(0.05**2 + 0.6**2) - 0.18,
    assertion(approx(G3, G3x)).

test(shield_levels_order_moves_by_direction_from_the_vetoed_one) :-
    % a vetoed east is replaced by a safe move 1 compass step off it, else
    % 2 (stop among them), 3, 4, each level in moves/1's order (with its
    % place there); a vetoed stop by any compass move
    cognitive:shield_levels(east, L1),
    assertion(L1 == [[2-northeast, 4-southeast], [1-north, 5-south, 9-stop],
                     [6-southwest, 8-northwest], [7-west]]),
    cognitive:shield_levels(stop, L2),
    assertion(L2 == [[1-north, 2-northeast, 3-east, 4-southeast, 5-south, 6-southwest,
                      7-west, 8-northwest]]),
    forall(cognitive:shield_levels(A, Ls),
           ( append(Ls, All), pairs_values(All, Mvs), msort(Mvs, Sorted),
             cognitive:moves(Moves), subtract(Moves, [A], Others), msort(Others, Expected),
             assertion(Sorted == Expected) )).

test(shield_notes_when_no_move_is_safe, [cleanup(end_mission(t1))]) :-
    % movers close on every side: every move leaves less than the margin
    start_world(t1, [], []),
    Movers = [o(1.2, 2.0, 0.09, -0.5, 0.0), o(0.8, 2.0, 0.09, 0.5, 0.0),
              o(1.0, 2.2, 0.09, 0.0, -0.5), o(1.0, 1.8, 0.09, 0.0, 0.5)],
    at(1.0, 2.0, 5.0, 2.0, Movers, At),
    step(t1, safe(east), 0, At, C0),
    C0 = command(_, false, goto_ball_500000, shield, _, _, Events),
    memberchk(event(shield, What), Events),
    assertion(sub_atom(What, _, _, 0, ' (no safe move: the largest gap)')).

test(shield_names_no_note_when_a_safe_move_is_left, [cleanup(end_mission(t1))]) :-
    start_world(t1, [], []),
    at(1.0, 2.0, 5.0, 2.0, [o(1.3, 2.0, 0.09, -0.4, 0.0)], At),
    step(t1, safe(east), 0, At, C0),
    C0 = command(_, false, goto_ball_500000, shield, _, go, [event(shield, What)]),
    assertion(\+ sub_atom(What, _, _, _, 'no safe move')).

test(plan_route_on_a_straight_way_is_empty, [cleanup(end_mission(t1))]) :-
    start_world(t1, [], []),
    at(1.0, 2.0, 5.0, 2.0, [], At),
    plan_route(t1, At, [], 0.08, R),
    assertion(R == route([])).

test(plan_route_to_a_goal_enclosed_within_rad_nz, [cleanup(end_mission(t1))]) :-
    % every cell within rad_nz (0.5) of the goal is within 0.59 m of the
    % big obstacle's centre; the corners of the searched square are not
    start_world(t1, [o(3.0, 2.0, 0.5)], []),
    at(1.0, 2.0, 3.0, 2.0, [], At),
    plan_route(t1, At, [], 0.0, R),
    assertion(R = no_route(_)),
    R = no_route(Why),
    assertion(sub_atom(Why, 0, _, _, 'the goal is enclosed')).

test(astar_round_a_wall_takes_a_shortest_path) :-
    % a wall of cells (4, 2)-(4, 4) between (2, 3) and (7, 3): round its
    % north end, 3 straight and 3 diagonal steps (the south way is as
    % long; the first found is kept)
    empty_grid(G),
    forall(member(J, [2, 3, 4]), block_cell(G, 4, J)),
    cognitive:astar(G, c(2, 3), c(7, 3), Cells),
    assertion(Cells == [c(2, 3), c(3, 4), c(3, 5), c(4, 5), c(5, 5), c(6, 4), c(7, 3)]).

test(plan_with_fallback_plans_round_the_statics_when_movers_close_the_way,
     [cleanup(end_mission(t1))]) :-
    % the ring's gap (east) is closed by a big mover: no route round it
    % (grown by its speed), with the margin or half of it; round the
    % static ring alone the way is straight through the gap
    findall(o(X, Y, 0.09),
            ( between(3, 21, K), A is K * pi / 12,
              X is 3.0 + 0.8 * cos(A), Y is 2.0 + 0.8 * sin(A) ),
            Ring),
    start_world(t1, Ring, []),
    at(2.6, 2.0, 5.0, 2.0, [o(3.75, 2.0, 0.6, 0.0, 0.1)], At),
    assertion(plan_route(t1, At, [o(3.75, 2.0, 0.65)], 0.04, no_route(_))),
    cognitive:plan_with_fallback(t1, At, 0.08, R),
    assertion(R == route([])).

test(final_step_takes_the_safe_one_of_two_steps, [cleanup(end_mission(t1))]) :-
    % north-east and east both end in the victory zone of the goal
    % (1.12, 2.04); a mover coming south from (1.05, 2.3) makes north-east
    % unsafe (predicted gap -0.08 m) and leaves east safe (0.05 m)
    start_world(t1, [], []),
    Mover = o(1.05, 2.3, 0.09, 0.0, -0.3),
    at(1.0, 2.0, 1.12, 2.04, [Mover], At),
    situation(0, At, S),
    assertion(\+ shield_move(t1, S, northeast, true, _)),
    assertion(shield_move(t1, S, east, true, _)),
    step(t1, not_safe(r1, r1, northeast), 0, At, C0),
    assertion(C0 = command(east, false, goto_ball_500000, final_step, _, go, [])).

test(astar_goes_straight_along_each_axis) :-
    empty_grid(G1),
    cognitive:astar(G1, c(5, 2), c(5, 6), Up),
    assertion(Up == [c(5, 2), c(5, 3), c(5, 4), c(5, 5), c(5, 6)]),
    empty_grid(G2),
    cognitive:astar(G2, c(2, 5), c(6, 5), East),
    assertion(East == [c(2, 5), c(3, 5), c(4, 5), c(5, 5), c(6, 5)]),
    empty_grid(G3),
    cognitive:astar(G3, c(2, 2), c(5, 5), Diagonal),
    assertion(Diagonal == [c(2, 2), c(3, 3), c(4, 4), c(5, 5)]).

test(route_points_replace_the_robots_and_the_goals_own_cells) :-
    empty_grid(G),
    % the path starts in the robot's cell and ends in the goal's
    cognitive:route_points(G, [c(1, 2), c(2, 2), c(3, 2)], 0.15, 0.25, 0.35, 0.25, P1),
    assertion(points_close(P1, [p(0.15, 0.25), p(0.25, 0.25), p(0.35, 0.25)])),
    % it starts in a cell beside the robot's and ends beside the goal's
    cognitive:route_points(G, [c(2, 2), c(3, 2)], 0.15, 0.25, 0.45, 0.25, P2),
    assertion(points_close(P2, [p(0.15, 0.25), p(0.25, 0.25), p(0.35, 0.25), p(0.45, 0.25)])),
    % the same, off by one cell in y
    cognitive:route_points(G, [c(1, 3), c(2, 3)], 0.15, 0.25, 0.25, 0.45, P3),
    assertion(points_close(P3, [p(0.15, 0.25), p(0.15, 0.35), p(0.25, 0.35), p(0.25, 0.45)])).

test(movers_as_obstacles_are_the_moving_ones_grown) :-
    cognitive:movers_as_obstacles([obstacles([o(1.0, 1.0, 0.1, 0.0, 0.0), o(2.0, 2.0, 0.1, 0.2, 0.0),
                                              o(3.0, 3.0, 0.1, 0.0, 0.4)])], Extra),
    assertion(Extra = [o(2.0, 2.0, _), o(3.0, 3.0, _)]),
    Extra = [o(_, _, R1), o(_, _, R2)],
    assertion(approx(R1, 0.2)), assertion(approx(R2, 0.3)).

test(plan_with_fallback_goes_round_a_mover, [cleanup(end_mission(t1))]) :-
    start_world(t1, [], []),
    at(1.0, 2.0, 5.0, 2.0, [o(3.0, 2.0, 0.3, 0.0, 0.1)], At),
    cognitive:plan_with_fallback(t1, At, 0.08, R),
    assertion(R = route([_|_])).

test(target_progress_towards_a_subgoal, [cleanup(end_mission(t1))]) :-
    start_with_subgoal(t1, [], 2.0, 2.0),
    assertion(cognitive:target_progress(t1, [robot(1.0, 2.0)], false)),   % the first distance
    assertion(\+ cognitive:target_progress(t1, [robot(1.0, 2.0)], true)), % no closer
    assertion(cognitive:target_progress(t1, [robot(1.1, 2.0)], false)).

test(subgoal_blocked_by_a_mover_not_by_a_static_obstacle, [cleanup(end_mission(t1))]) :-
    start_with_subgoal(t1, [], 3.0, 2.0),           % the subgoal on the goal's y
    assertion(subgoal_blocked(t1, [o(3.0, 2.0, 0.09, 0.0, 0.1)], go, subgoal)),
    assertion(\+ subgoal_blocked(t1, [o(3.0, 2.0, 0.09, 0.0, 0.0)], go, _)),
    end_mission(t1),
    start_with_subgoal(t1, [], 5.0, 2.0),           % the subgoal on the goal: left alone
    assertion(\+ subgoal_blocked(t1, [o(5.0, 2.0, 0.09, 0.0, 0.1)], go, _)).

test(subgoal_blocked_without_a_route_goes_on_with_the_kb, [cleanup(end_mission(t1))]) :-
    ring_statics(Ring),
    start_with_subgoal(t1, Ring, 3.2, 2.0),
    at(3.0, 2.0, 5.0, 2.0, [o(3.2, 2.0, 0.09, 0.0, 0.1)], S),
    cognitive:meta_rule(subgoal_blocked, t1, [], S, subgoal, none, NewMode, Effect),
    assertion(NewMode == go),
    assertion(Effect == replace([])).

test(surrounded_by_static_obstacles_escapes, [cleanup(end_mission(t1))]) :-
    start_escape(t1, []),
    step(t1, not_safe(r1, r3, east), 0, [danger_quadrants(3), closest(static)], C0),
    assertion(mode(C0, escape)),
    event_names(C0, Names),
    assertion(memberchk(surrounded, Names)).

test(first_response_detour_answers_the_first_stall_by_a_detour, [cleanup(end_mission(t1))]) :-
    wall_statics(Wall),
    start_world(t1, Wall, [oscillation_window(4), detour_ticks(3), first_response(detour)]),
    at(2.6, 2.0, 5.0, 2.0, [], At),
    oscillate(t1, At, C4),
    assertion(C4 = command(_, false, goto_ball_500000, detour, _, detour(_, _), [event(oscillation, _)])).

test(after_the_plan_budget_a_stall_gives_up_only_after_a_third_of_give_up_ticks,
     [cleanup(end_mission(t1))]) :-
    start_world(t1, [], [give_up_ticks(300), plan_budget(2)]),
    budget_stall(t1, 100, M1), assertion(M1 == gave_up),      % 3 * 100 >= 300
    budget_stall(t1, 99, M2), assertion(M2 = detour(_, _)).

:- end_tests(cognitive_boundaries).


                 /*******************************
                 *     MEMBERCHK EXPANSION      *
                 *******************************/

%   cognitive.pl compiles memberchk/2 of a list written in the clause as
%   unifications, and memberchk/2 of a percept or situation fact as a
%   try at its place first (goal_expansion/2).  Both must do exactly what
%   memberchk/2 does: succeed or fail alike, with the same bindings of
%   the fact and the list (compared as variants after the call), on
%   lists in the order the reactive level sends, in other orders, with
%   unbound elements, duplicates and partial lists.

:- begin_tests(memberchk_expansion).

pattern(robot(_, _)).
pattern(robot(zone, _)).
pattern(robot(zone, victory)).
pattern(goal(_, _)).
pattern(obstacles(_)).
pattern(tick(_)).
pattern(progress(true)).
pattern(closest(static)).
pattern(danger_quadrants(_)).
pattern(obstacle(direction, _)).
pattern(target(direction, _)).
pattern(target(quadrant, _)).
pattern(escape(_)).

element(robot(1.0, 2.0)).
element(robot(zone, safe)).
element(robot(zone, victory)).
element(robot(_, safe)).
element(goal(5.0, 2.0)).
element(goal(_, 3.0)).
element(obstacles([])).
element(tick(4)).
element(tick(_)).
element(progress(false)).
element(progress(true)).
element(closest(static)).
element(danger_quadrants(2)).
element(obstacle(direction, east)).
element(obstacle(quadrant, r2)).
element(target(quadrant, r1)).
element(target(direction, west)).
element(target(_, north)).
element(escape([robot(zone, safe)])).
element(_).

canonical([robot(1.0, 2.0), goal(5.0, 2.0), obstacles([]), progress(true), tick(4), danger_quadrants(0),
           closest(static), approaching(false), obstacle(direction, east), escape([])]).
canonical([robot(zone, safe), target(quadrant, r1), obstacle(quadrant, r2), target(direction, west)]).

random_list(Seed, L) :-
    % a third of the lists: a canonical one with up to three elements
    % replaced by others; the rest random; some partial
    set_random(seed(Seed)),
    findall(E, element(E), Pool),
    (   Seed mod 3 =:= 0
    ->  findall(C, canonical(C), Cs),
        Which is Seed mod 2,
        nth0(Which, Cs, L0),
        random_between(0, 3, K),
        replace_random(K, Pool, L0, L1)
    ;   random_between(0, 8, N),
        length(L1, N),
        maplist([E]>>random_member(E, Pool), L1)
    ),
    (   Seed mod 5 =:= 0
    ->  append(L1, _, L)
    ;   L = L1
    ).

replace_random(0, _, L, L) :-
    !.
replace_random(K, Pool, L0, L) :-
    length(L0, N),
    random_between(1, N, I),
    random_member(E, Pool),
    length(Front, I), append(Front, [_|Back], [x|L0]), Front = [x|Front1],
    append(Front1, [E|Back], L1),
    K1 is K - 1,
    replace_random(K1, Pool, L1, L).

same_as_memberchk(X0, L0) :-
    copy_term(X0-L0, X1-L1),
    copy_term(X0-L0, X2-L2),
    % the list unknown when the clause is compiled (as the percept and
    % the situation are), the fact's shape known, as in cognitive.pl
    (   is_list(L0), ground(L0), var(X0)
    ->  expand_goal(cognitive:memberchk(X1, L1), Expanded)      % a list written out
    ;   expand_goal(cognitive:memberchk(X1, LV), Expanded), LV = L1
    ),
    assertion(Expanded \= cognitive:memberchk(_, _)),
    (   lists:memberchk(X2, L2) -> R2 = yes(X2-L2) ; R2 = no ),
    (   call(Expanded) -> R1 = yes(X1-L1) ; R1 = no ),
    (   R1 = yes(_), R2 = yes(_) -> assertion(R1 =@= R2) ; assertion(R1 == R2) ).

test(situation_and_percept_facts_as_memberchk, [forall(between(1, 400, Seed))]) :-
    random_list(Seed, L),
    forall(pattern(P), same_as_memberchk(P, L)).

test(canonical_lists_take_the_fast_path_and_agree) :-
    forall(( canonical(L), pattern(P) ), same_as_memberchk(P, L)).

test(earlier_facts_that_could_unify_are_not_skipped) :-
    % an element before the fact's place that could unify with it (an
    % unbound argument where the order has an atom, an unbound element)
    % is memberchk/2's answer, not the fact at its place
    forall(member(P-L, [ target(direction, _)-[robot(zone, safe), target(_, north), obstacle(quadrant, r2), target(direction, west)],
                         target(direction, _)-[robot(zone, safe), _, obstacle(quadrant, r2), target(direction, west)],
                         obstacle(direction, _)-[robot(1.0, 2.0), goal(5.0, 2.0), obstacles([]), progress(true), tick(4),
                                                  danger_quadrants(0), closest(static), obstacle(_, north), obstacle(direction, east)],
                         goal(_, _)-[robot(1.0, 2.0), _, goal(5.0, 2.0)],
                         robot(zone, _)-[robot(_, safe), target(quadrant, r1)] ]),
           same_as_memberchk(P, L)).

test(a_fact_of_its_kind_that_does_not_unify_ends_the_search_only_in_a_whole_list) :-
    % the fact at its place is of its kind but another value: in a list
    % that is the order's whole, memberchk/2 fails (whole_order/2, no
    % search); with the fact again after the order's end, or in a
    % partial list, the search finds it (or binds the tail) as ever
    findall(C, canonical(C), [Situation, Percept]),
    forall(member(P-L0, [ progress(false)-Situation, closest(moving)-Situation, approaching(true)-Situation,
                          robot(zone, victory)-Percept, target(direction, north)-Percept ]),
           ( assertion(\+ lists:memberchk(P, L0)),
             same_as_memberchk(P, L0),
             append(L0, [P], L1), same_as_memberchk(P, L1),
             append(L0, _, L2), same_as_memberchk(P, L2) )),
    assertion(cognitive:whole_order(2, Situation)),
    assertion(cognitive:whole_order(1, Percept)),
    append(Situation, [tick(5)], Longer),
    assertion(\+ cognitive:whole_order(2, Longer)).

test(written_out_lists_as_memberchk, [forall(member(X, [go, subgoal, wait, escape, detour(left, 3), _, detour(_, _)]))]) :-
    forall(member(L, [[go, subgoal, detour(_, _)], [go], [wait, go, subgoal], [north, east]]),
           same_as_memberchk(X, L)).

:- end_tests(memberchk_expansion).
