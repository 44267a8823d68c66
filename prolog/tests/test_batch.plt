/*  Tests for the lockstep batches (prolog/batch.pl).

    Run from any directory with

        swipl -g run_tests -t halt prolog/tests/test_batch.plt

    Two identical missions are run side by side: one agent per batch call
    through tick_all/4, its twin one tick at a time through tick/4; the
    commands and the mission logs must be the same, tick for tick.
*/

:- module(test_batch, []).

:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module('../instinctive').
:- use_module('../cognitive').
:- use_module('../batch').

:- dynamic test_dir/1.

:- prolog_load_context(directory, Dir),
   retractall(test_dir(_)),
   assertz(test_dir(Dir)).

kb_path(Name, Path) :-
    test_dir(Dir),
    atomic_list_concat([Dir, '/../../kbs/', Name, '.pl'], Path0),
    absolute_file_name(Path0, Path).

setup_kbs :-
    forall(member(KB, [goto_ball_500000, escape_500000]),
           ( kb_path(KB, P), load_kb(P, KB) )).

cleanup :-
    forall(member(A, [b1, b2, r1, r2]), end_mission(A)),
    forall(( member(KB, [goto_ball_500000, escape_500000]), loaded_kb(KB, _) ), unload_kb(KB)).

start(A) :-
    start_mission(A, [goal(ball, goto_ball_500000)], [escape_kb(escape_500000)]).

%   The percepts and situations of a made-up run: safe, then not safe
%   with obstacles on several sides, a collision, safe again.
step(T, Percept, Situation) :-
    I is T mod 7,
    nth0(I, [safe, not_safe, not_safe, collision, not_safe, safe, safe], Zone),
    Percept = [robot(zone, Zone), target(quadrant, r1), obstacle(quadrant, r3),
               target(direction, east)],
    D is T mod 4,
    Situation = [tick(T), danger_quadrants(D), closest(moving), approaching(true),
                 progress(false), obstacle(direction, west),
                 escape([robot(zone, not_safe), target(quadrant, r2),
                         obstacle(quadrant, r3), target(direction, north)])].

:- begin_tests(tick_all, [setup(setup_kbs), cleanup(cleanup)]).

test(same_commands_and_logs_as_tick_by_tick) :-
    maplist(start, [b1, b2, r1, r2]),
    forall(between(0, 40, T),
           ( step(T, P, S),
             tick_all([b1, b2], [P, P], [S, S], [C1, C2]),
             tick(r1, P, S, R1),
             tick(r2, P, S, R2),
             assertion(C1 == R1), assertion(C2 == R2) )),
    mission_log(b1, L1), mission_log(r1, R),
    assertion(L1 == R), assertion(R \== []),
    mission_log(b2, L2), assertion(L2 == R).

test(empty_batch) :-
    tick_all([], [], [], Cs),
    assertion(Cs == []).

test(lists_of_other_lengths, [error(domain_error(batch_of_equal_lengths, _))]) :-
    start(b1),
    step(0, P, S),
    tick_all([b1], [P, P], [S], _).

test(timed_gives_the_same_commands) :-
    maplist(start, [b1, r1]),
    step(0, P, S),
    tick_all_timed([b1], [P], [S], [C], Secs),
    tick(r1, P, S, R),
    assertion(C == R),
    assertion(number(Secs)), assertion(Secs >= 0).

:- end_tests(tick_all).
