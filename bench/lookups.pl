/*  lookups.pl -- what the cognitive level's lookups cost, with a batch's worth of agents

        swipl bench/lookups.pl

    With the missions of 256 agents kept as prolog/cognitive.pl keeps
    them (the store of counters and settings, mission(Counters, Settings),
    in the global variable named by mission_store/2; the agenda), times one lookup of
    each as a tick makes it, less the loop's own cost (a call of true/0),
    over a million calls: docs/performance.md, "What is left".
*/

:- dynamic mission_store/2, agenda/2.

settings([escape_kb, surround_quadrants, stop_patience, oscillation_window, detour_ticks, world,
          statics, shield, plan, give_up_ticks, first_response, efficiency, plan_ahead, about_turn,
          final_step_spare]).

setup :-
    settings(Keys),
    forall(between(1, 256, I),
           ( atom_concat(robot_, I, A),
             atom_concat('$qlkb_cognitive_counters:', A, Key),
             findall(value(K), member(K, Keys), Vs), S =.. [settings|Vs],
             nb_setval(Key, mission(counters(0, 0, 0, 0, 0, 0, 0, u, u, u, u, u, [], u, u), S)),
             assertz(mission_store(A, Key)),
             assertz(agenda(A, [goal(ball, kb)]))
           )).

none.
a_setting :- mission_store(robot_77, Key), nb_getval(Key, mission(_, S)), arg(6, S, _).
a_counter :- mission_store(robot_77, Key), nb_getval(Key, mission(C, _)), arg(3, C, _).
the_agenda :- agenda(robot_77, _).

per_call(Goal, N, Seconds) :-
    statistics(cputime, T0),
    forall(between(1, N, _), Goal),
    statistics(cputime, T1),
    Seconds is (T1 - T0) / N.

:- initialization(main, main).

main :-
    setup,
    N = 1000000,
    per_call(none, N, Loop),
    forall(member(Goal-What, [a_setting-'a setting (mission_store/2, nb_getval/2, arg/3)',
                              a_counter-'a counter (mission_store/2, nb_getval/2, arg/3)',
                              the_agenda-'the agenda (agenda/2)']),
           ( per_call(Goal, N, T),
             Ns is (T - Loop) * 1.0e9,
             format("~w~t~60|~0f ns~n", [What, Ns])
           )).
