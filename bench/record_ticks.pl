/*  Record what the reactive level asks of the cognitive level, for
    bench/replay_ticks.pl.

    Loaded into the process of a lockstep run (bench/record_ticks.py),
    record_on/0 wraps cognitive:start_mission/3, cognitive:goal_reached/3,
    cognitive:end_mission/1 and batch:tick_all/4 (wrap_predicate/4): each
    call made from outside them is noted with its inputs, in order (a
    call one of them makes itself, such as start_mission's end_mission,
    is not: the replay makes it again).  record_dump(+File, +KBs) writes
    kb(Name, Path) for each Name-Path of KBs, then the calls, one term a
    line, and turns the recording off.
*/

:- module(record_ticks, [record_on/0, record_dump/2]).

:- dynamic recorded/1.

record_on :-
    retractall(recorded(_)),
    nb_setval(record_ticks_depth, 0),
    wrap(cognitive:start_mission(_, _, _)),
    wrap(cognitive:goal_reached(_, _, _)),
    wrap(cognitive:end_mission(_)),
    wrap_tick_all.

wrap(M:Head) :-
    wrap_predicate(M:Head, record_ticks, Wrapped, record_ticks:noted(M:Head, M:Head, Wrapped)).

wrap_tick_all :-
    wrap_predicate(batch:tick_all(As, Ps, Ss, Cs), record_ticks, Wrapped,
                   record_ticks:noted(batch:tick_all(As, Ps, Ss, _), batch:tick_all(As, Ps, Ss, Cs), Wrapped)).

%   noted(+Note, +Call, :Wrapped): Note recorded if the call is made from
%   outside the wrapped predicates, then Wrapped called.

noted(Note, _, Wrapped) :-
    nb_getval(record_ticks_depth, D),
    (   D =:= 0
    ->  assertz(recorded(Note))
    ;   true
    ),
    D1 is D + 1,
    nb_setval(record_ticks_depth, D1),
    call_cleanup(Wrapped, nb_setval(record_ticks_depth, D)).

record_dump(File, KBs) :-
    nb_setval(record_ticks_depth, 1),   % recording off (the wrappers stay: unwrapping them
                                        % upsets SWI-Prolog 9.0's atom counts)
    setup_call_cleanup(open(File, write, Out),
                       ( forall(member(Name-Path, KBs), write_call(Out, kb(Name, Path))),
                         forall(recorded(T), write_call(Out, T)) ),
                       close(Out)),
    retractall(recorded(_)).

write_call(Out, T) :-                   % floats written so that they read back exactly
    write_canonical(Out, T),
    write(Out, '.\n').
