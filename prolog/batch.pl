:- module(batch,
          [ tick_all/4,                 % +Agents, +Percepts, +Situations, -Commands
            tick_all_timed/5            % +Agents, +Percepts, +Situations, -Commands, -Seconds
          ]).
:- use_module(cognitive, [tick/4]).
:- use_module(library(error), [must_be/2, domain_error/2]).

/** <module> Lockstep batches of the cognitive level

One call from the reactive level ticks every agent of a batch: the
evaluation runs many episodes side by side, one tick at a time, and
crosses from Python to Prolog once per tick for all of them rather than
once per agent.  Each agent's tick is cognitive:tick/4, with the same
meta-rules and the same mission state, so a batch decides exactly what
the agents ticked one by one would.
*/

%!  tick_all(+Agents, +Percepts, +Situations, -Commands) is det.
%
%   Commands is the list of the commands cognitive:tick/4 gives for each
%   agent of Agents with its percept and situation, the N-th of each
%   list going together; the agents are ticked in the order of the list.
%   The three lists must be of the same length (a domain_error
%   otherwise, before any agent is ticked); tick/4's errors are raised
%   as they are, for the first agent that raises one.

tick_all(Agents, Percepts, Situations, Commands) :-
    must_be(list, Agents),
    must_be(list, Percepts),
    must_be(list, Situations),
    length(Agents, N),
    (   length(Percepts, N), length(Situations, N)
    ->  true
    ;   domain_error(batch_of_equal_lengths, lengths(Agents, Percepts, Situations))
    ),
    ticks(Agents, Percepts, Situations, Commands).

%   ticks(+Agents, +Percepts, +Situations, -Commands): maplist/5 of
%   tick/4 written out (a call of tick/4 for each agent, not a meta-call
%   of it).

ticks([], [], [], []).
ticks([A|As], [P|Ps], [S|Ss], [C|Cs]) :-
    tick(A, P, S, C),
    ticks(As, Ps, Ss, Cs).

%!  tick_all_timed(+Agents, +Percepts, +Situations, -Commands, -Seconds) is det.
%
%   As tick_all/4, and Seconds is the CPU time of the process that the
%   ticks took inside Prolog (for bench/batch.py: the cost per agent-tick
%   without the crossing from Python).

tick_all_timed(Agents, Percepts, Situations, Commands, Seconds) :-
    statistics(process_cputime, T0),
    tick_all(Agents, Percepts, Situations, Commands),
    statistics(process_cputime, T1),
    Seconds is T1 - T0.
