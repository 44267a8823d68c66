:- module(user_meta,
          [ load_meta_rules/2,          % +File, -Result
            unload_meta_rules/0
          ]).
:- use_module(cognitive, []).
:- use_module(library(lists), [member/2]).
:- use_module(library(aggregate), [aggregate_all/3]).
:- use_module(library(error), [must_be/2]).

:- use_module(kb_reader, [message_string/2]).

/** <module> Loading a user's meta-rule file for the cognitive level

A meta-rule file is the user's own Prolog code: clauses of the hook
cognitive:user_meta_rule/9 (see prolog/cognitive.pl and docs/agent.md)
and whatever helpers they call.  Unlike a KB, which is data and never
run, this file is *consulted*: its directives run and its clauses are
compiled, with the privileges of the process.  Load only files you
trust, as you would any program.

Consulting a file with a syntax error only prints a warning and loads
the rest, and embedded in Python (pyswip) that warning is easy to miss.
load_meta_rules/2 collects every error and warning printed while the
file loads, with its line, and reports them instead; a file with an
error, or one that defines no user meta-rule, is refused.
*/

:- dynamic
    collecting_/2,                      % Thread, Problem
    loaded_/1.                          % AbsFile

%!  load_meta_rules(+File, -Result) is det.
%
%   Consult File, the user's meta-rule file, into module `user`.
%   Result is ok(Count, Warnings), Count the number of
%   cognitive:user_meta_rule/9 clauses File defines and Warnings a list
%   of problem(Line, Message) for the warnings printed while it loaded
%   (singleton variables and the like); or `invalid(Problems)`, a list
%   of problem(Line, Message) (Line 0 for the file as a whole): every
%   error printed while loading (syntax errors, failed or raising
%   directives), or that the file defines no user meta-rule.  On
%   `invalid`, the clauses File defined are removed again, so that a
%   half-loaded file never takes part in a mission.  Loading the same
%   file again replaces its clauses.

load_meta_rules(File, Result) :-
    must_be(atom, File),
    (   catch(absolute_file_name(File, Abs, [access(read), file_errors(fail)]), _, fail),
        exists_file(Abs)
    ->  load_collecting(Abs, Problems, Warnings),
        aggregate_all(count, user_rule_from(Abs), Count),
        (   Problems \== []
        ->  unload_file(Abs),
            Result = invalid(Problems)
        ;   Count =:= 0
        ->  unload_file(Abs),
            format(string(Msg), "defines no cognitive:user_meta_rule/9 clause; write clauses such as cognitive:user_meta_rule(first, Name, Agent, Percept, Situation, Mode, Decision, NewMode, Effect) :- ... (docs/agent.md)", []),
            Result = invalid([problem(0, Msg)])
        ;   Result = ok(Count, Warnings),
            retractall(loaded_(Abs)),
            assertz(loaded_(Abs))
        )
    ;   format(string(Msg), "cannot read ~w: no such file", [File]),
        Result = invalid([problem(0, Msg)])
    ).

%!  unload_meta_rules is det.
%
%   Unload every file load_meta_rules/2 loaded: afterwards only the
%   built-in meta-rules (and any asserted user_meta_rule/9 clauses) are
%   left.

unload_meta_rules :-
    forall(retract(loaded_(Abs)), unload_file(Abs)).

user_rule_from(Abs) :-
    catch(clause(cognitive:user_meta_rule(_, _, _, _, _, _, _, _, _), _, Ref), _, fail),
    clause_property(Ref, file(Abs)).

%   load_collecting(+Abs, -Errors, -Warnings)
%
%   Consult Abs with user:message_hook/3 collecting, for this thread,
%   every error and warning message as problem(Line, Message); they are
%   not printed.

load_collecting(Abs, Errors, Warnings) :-
    thread_self(Me),
    retractall(collecting_(Me, _)),
    setup_call_cleanup(
        asserta(collecting_(Me, collecting), Marker),
        catch(load_files(user:Abs, [if(true)]), Error,
              ( message_string(Error, Msg),
                assertz(collecting_(Me, problem(error, 0, Msg)))
              )),
        erase(Marker)),
    findall(problem(L, M), retract(collecting_(Me, problem(error, L, M))), Errors0),
    findall(problem(L, M), retract(collecting_(Me, problem(warning, L, M))), Warnings),
    sort(1, @=<, Errors0, Errors).

:- multifile user:message_hook/3.

user:message_hook(Term, Kind, _Lines) :-
    memberchk(Kind, [error, warning]),
    thread_self(Me),
    collecting_(Me, collecting),
    !,
    message_line(Term, Line),
    message_string(Term, Msg0),
    strip_location(Msg0, Msg),
    (   Term = goal_failed(_, _)                 % a directive that failed
    ->  Severity = error
    ;   Severity = Kind
    ),
    assertz(collecting_(Me, problem(Severity, Line, Msg))).

%   message_line(+Term, -Line): the line a load message is about.

message_line(error(_, file(_, Line, _, _)), Line) :- integer(Line), !.
message_line(error(_, stream(_, Line, _, _)), Line) :- integer(Line), !.
message_line(_, Line) :-
    source_location(_, Line),
    !.
message_line(_, 0).

%   strip_location(+Msg0, -Msg): the message without a leading
%   "File:Line:Col: " that the caller prints itself.

strip_location(Msg0, Msg) :-
    (   sub_string(Msg0, B, _, A, ": "),
        sub_string(Msg0, 0, B, _, Prefix),
        sub_atom(Prefix, 0, 1, _, '/'),
        split_string(Prefix, ":", "", [_, LineS|_]),
        number_string(_, LineS)
    ->  sub_string(Msg0, _, A, 0, Msg1),
        (   sub_string(Msg1, B2, _, A2, ": "),
            sub_string(Msg1, 0, B2, _, ColS),
            number_string(_, ColS)
        ->  sub_string(Msg1, _, A2, 0, Msg)
        ;   Msg = Msg1
        )
    ;   Msg = Msg0
    ).
