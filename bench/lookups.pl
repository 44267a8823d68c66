/*  lookups.pl -- what the cognitive level's lookups cost, with a batch's worth of agents

        swipl bench/lookups.pl

    With the missions of 256 agents kept as prolog/cognitive.pl keeps
    them (the store mission(Counters, Settings, state(Mode, Goals)) in
    the global variable named by mission_store/2), times one lookup of a
    setting, a counter and the agenda, less the loop's own cost (a call
    of true/0), over a million calls: by the agent's name (the store
    looked up: what an access outside a tick costs, and what every access
    of a tick cost before the handle), and through the handle
    '$mission'(Agent, Counters, Settings, State) a tick looks up once and
    passes on (an arg/3 or two).  docs/performance.md, "What is left".
*/

:- dynamic mission_store/2.

settings([escape_kb, surround_quadrants, stop_patience, oscillation_window, detour_ticks, world,
          statics, shield, plan, give_up_ticks, first_response, efficiency, plan_ahead, about_turn,
          final_step_spare]).

setup :-
    settings(Keys),
    forall(between(1, 256, I),
           ( atom_concat(robot_, I, A),
             atom_concat('$qlkb_cognitive_counters:', A, Key),
             findall(value(K), member(K, Keys), Vs), S =.. [settings|Vs],
             nb_setval(Key, mission(counters(0, 0, 0, 0, 0, 0, 0, u, u, u, u, u, [], u, u), S,
                                    state(go, [goal(ball, kb)]))),
             assertz(mission_store(A, Key))
           )),
    mission_store(robot_77, Key77),
    nb_getval(Key77, mission(C, S77, St)),
    nb_setval(handle, '$mission'(robot_77, C, S77, St)).

none.
a_setting :- mission_store(robot_77, Key), nb_getval(Key, mission(_, S, _)), arg(6, S, _).
a_counter :- mission_store(robot_77, Key), nb_getval(Key, mission(C, _, _)), arg(3, C, _).
the_agenda :- mission_store(robot_77, Key), nb_getval(Key, mission(_, _, St)), arg(2, St, _).
h_setting(H) :- arg(3, H, S), arg(6, S, _).
h_counter(H) :- arg(2, H, C), arg(3, C, _).
h_agenda(H) :- arg(4, H, St), arg(2, St, _).

per_call(Goal, N, Seconds) :-
    statistics(cputime, T0),
    forall(between(1, N, _), Goal),
    statistics(cputime, T1),
    Seconds is (T1 - T0) / N.

:- initialization(main, main).

main :-
    setup,
    nb_getval(handle, H),
    N = 1000000,
    per_call(none, N, Loop),
    forall(member(Goal-What, [a_setting-'a setting by name (mission_store/2, nb_getval/2, arg/3)',
                              a_counter-'a counter by name (mission_store/2, nb_getval/2, arg/3)',
                              the_agenda-'the agenda by name (mission_store/2, nb_getval/2, arg/3)',
                              h_setting(H)-'a setting through the handle (arg/3 twice)',
                              h_counter(H)-'a counter through the handle (arg/3 twice)',
                              h_agenda(H)-'the agenda through the handle (arg/3 twice)']),
           ( per_call(Goal, N, T),
             Ns is (T - Loop) * 1.0e9,
             format("~w~t~62|~0f ns~n", [What, Ns])
           )).
