/*  Replay a recorded lockstep run of the cognitive level in plain swipl.

        swipl bench/replay_ticks.pl out/ticks.txt [Repeats]

    The file (written by `.venv/bin/python bench/record_ticks.py`) holds,
    one term a line, what the reactive level asked of Prolog during a
    lockstep run of the agent: the KBs it loaded (kb(Name, Path)), then
    in order every cognitive:start_mission/3, cognitive:goal_reached/3,
    cognitive:end_mission/1 and batch:tick_all/4 (with its agents,
    percepts and situations; the commands left unbound).  The replay
    makes the same calls on the same inputs, Repeats times (3), and
    prints for each the CPU time and the inferences an agent-tick inside
    batch:tick_all/4 (the figure of bench/batch.py's "ticks inside
    Prolog", without Python), and a hash of every command the ticks
    gave.  The inputs do not depend on the answers (they were recorded),
    so the hash says whether an edit of the meta-rules changed any
    decision of the run: the same hash, the same commands.

    The file is data: it is read term by term, and only the five forms
    above are accepted (anything else stops the replay with its line);
    nothing in it is run as code.
*/

:- initialization(main, main).

:- use_module('../prolog/instinctive').
:- use_module('../prolog/cognitive').
:- use_module('../prolog/batch').
:- use_module(library(sha), [sha_hash/3, hash_atom/2]).
:- use_module(library(apply), [include/3]).
:- use_module(library(yall)).
:- use_module(library(aggregate), [aggregate_all/3]).

%   With QLKB_REPLAY_SHIM naming the compiled bench/callgrind_shim.c
%   (bench/replay_instructions.sh), cg_on/0 and cg_off/0 switch
%   callgrind's count on and off around each batch:tick_all/4; else
%   they do nothing.  With QLKB_REPLAY_WITHOUT too, a comma-separated
%   list of Module:Name/Arity (bench/replay_instructions.sh --without),
%   each call of those predicates inside the ticks is left out of the
%   count: each is wrapped (wrap_predicate/4) in cg_pause/0 and
%   cg_resume/0, which makes its calls deterministic -- the commands
%   hash says whether that changed anything.

:- (   getenv('QLKB_REPLAY_SHIM', Shim)
   ->  use_foreign_library(Shim)
   ;   assertz((cg_on :- true)),
       assertz((cg_off :- true)),
       assertz((cg_pause :- true)),
       assertz((cg_resume :- true))
   ).

without_predicates :-
    (   getenv('QLKB_REPLAY_WITHOUT', Spec), Spec \== ''
    ->  atomic_list_concat(Specs, ',', Spec),
        forall(member(S, Specs), without(S))
    ;   true
    ).

without(S) :-
    (   catch(term_to_atom(M:N/A, S), _, fail),
        atom(M), atom(N), integer(A), A >= 0,
        functor(Head, N, A),
        current_predicate(M:N/A)
    ->  assertz(without_spec(S)),
        wrap_predicate(M:Head, qlkb_replay_without, W,
                       ( user:cg_pause, flag(without_calls(S), C, C + 1),
                         ( W -> user:cg_resume ; user:cg_resume, fail ) ))
    ;   format(user_error, "--without ~w: not a defined Module:Name/Arity~n", [S]),
        halt(2)
    ).

:- dynamic without_spec/1.

%   without_called: every predicate left out was called during the
%   ticks.  One that never was is compiled inline where it is called
%   (cognitive.pl's inline_goal/1: its clause's body stands in its
%   callers, and the wrapper is never reached) or is not on the ticks'
%   path: its count would be the plain count, and is refused.

without_called :-
    forall(without_spec(S),
           (   flag(without_calls(S), N, N), N > 0
           ->  true
           ;   format(user_error, "--without ~w: never called inside the ticks (compiled inline where it is called, or not on their path), so nothing would be left out~n", [S]),
               halt(2)
           )).

main :-
    current_prolog_flag(argv, Argv),
    (   Argv = [File|Rest], ( Rest == [] -> Repeats = 3 ; Rest = [R0], atom_number(R0, Repeats), integer(Repeats), Repeats > 0 )
    ->  true
    ;   format(user_error, "usage: swipl bench/replay_ticks.pl FILE [REPEATS]~n", []),
        halt(2)
    ),
    catch(read_calls(File, Calls), E, (print_message(error, E), halt(1))),
    without_predicates,
    include([C]>>(C = tick(As, _, _), As \== []), Calls, Ticks),
    aggregate_all(sum(N), ( member(tick(As, _, _), Ticks), length(As, N) ), AgentTicks),
    length(Ticks, NCalls),
    format("~w: ~D agent-ticks in ~D calls of batch:tick_all/4~n", [File, AgentTicks, NCalls]),
    forall(between(1, Repeats, I),
           ( replay(Calls, Seconds, Inferences, Hash),
             Us is Seconds * 1.0e6 / max(1, AgentTicks),
             Inf is Inferences / max(1, AgentTicks),
             nb_getval(replay_start_seconds, SS), nb_getval(replay_starts, NS),
             Start is SS * 1.0e6 / max(1, NS),
             format("run ~w: ~2f us and ~1f inferences an agent-tick inside Prolog (CPU), ~1f us a mission start; commands hash ~w~n",
                    [I, Us, Inf, Start, Hash]) )),
    without_called.

%   read_calls(+File, -Calls): the file's terms, checked, as kb/2,
%   start/3, goal/3, end/1 and tick/3 (KBs loaded as they are read).

read_calls(File, Calls) :-
    setup_call_cleanup(open(File, read, In),
                       read_all(In, File, Calls),
                       close(In)).

read_all(In, File, Calls) :-
    read_term(In, T, [syntax_errors(error), term_position(Pos)]),
    stream_position_data(line_count, Pos, Line),
    (   T == end_of_file
    ->  Calls = []
    ;   call_of(T, File, Line, C)
    ->  ( C = kb(Name, Path) -> replay_load_kb(Name, Path), Calls = Rest ; Calls = [C|Rest] ),
        read_all(In, File, Rest)
    ;   format(user_error, "~w:~w: not a recorded call: ~q~n", [File, Line, T]),
        halt(1)
    ).

call_of(kb(Name, Path), _, _, kb(Name, Path)) :- atom(Name), atom(Path).
call_of(cognitive:start_mission(A, G, O), _, _, start(A, G, O)) :- atom(A), ground(G-O).
call_of(cognitive:goal_reached(A, I, T), _, _, goal(A, I, T)) :- atom(A), integer(I), integer(T).
call_of(cognitive:end_mission(A), _, _, end(A)) :- atom(A).
call_of(batch:tick_all(As, Ps, Ss, _), _, _, tick(As, Ps, Ss)) :- ground(As-Ps-Ss).

replay_load_kb(Name, Path) :-
    instinctive:load_kb_result(Path, Name, Result),
    (   Result == ok
    ->  true
    ;   format(user_error, "loading ~w from ~w: ~q~n", [Name, Path, Result]),
        halt(1)
    ).

%   replay(+Calls, -Seconds, -Inferences, -Hash)

replay(Calls, Seconds, Inferences, Hash) :-
    nb_setval(replay_seconds, 0.0),
    nb_setval(replay_inferences, 0),
    nb_setval(replay_hash, 0),
    nb_setval(replay_start_seconds, 0.0),
    nb_setval(replay_starts, 0),
    forall(member(C, Calls), replay_call(C)),
    nb_getval(replay_seconds, Seconds),
    nb_getval(replay_inferences, Inferences),
    nb_getval(replay_hash, Hash).

replay_call(start(A, G, O)) :-
    statistics(process_cputime, T0),
    start_mission(A, G, O),
    statistics(process_cputime, T1),
    add(replay_start_seconds, T1 - T0),
    add(replay_starts, 1).
replay_call(goal(A, I, T)) :- goal_reached(A, I, T).
replay_call(end(A)) :- end_mission(A).
replay_call(tick(As, Ps, Ss)) :-
    garbage_collect,                    % each call starts with the same stacks
    statistics(inferences, I0),
    statistics(process_cputime, T0),
    cg_on,
    tick_all(As, Ps, Ss, Commands),
    cg_off,
    statistics(process_cputime, T1),
    statistics(inferences, I1),
    add(replay_seconds, T1 - T0),
    add(replay_inferences, I1 - I0 - 1),
    variant_sha1(Commands, Sha),
    nb_getval(replay_hash, H0),
    (   H0 == 0
    ->  H = Sha
    ;   atom_concat(H0, Sha, Both), sha_hash(Both, Bytes, []), hash_atom(Bytes, H)
    ),
    nb_setval(replay_hash, H).

add(Key, Delta) :-
    nb_getval(Key, V0),
    V is V0 + Delta,
    nb_setval(Key, V).
