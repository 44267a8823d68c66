:- module(repl,
          [ repl_start/0,
            repl_start/1,               % +Options
            rules/0,
            rules/1,                    % +KB
            mission/0,
            mission/1,                  % +Options
            step/1,                     % +Percept
            step/2                      % +Percept, +Situation
          ]).
:- use_module(instinctive).
:- use_module(kb_reader, [kb_terms/2]).
:- use_module(library(lists), [member/2, append/2, selectchk/3]).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module(library(aggregate), [aggregate_all/3]).
:- use_module(library(listing), [portray_clause/1]).

/** <module> The qlkb REPL: SWI-Prolog's toplevel over the instinctive (and cognitive) level

`qlkb repl [--cognitive] KB...` runs

    ==
    swipl -g repl:repl_start prolog/repl.pl -- KB...
    swipl -g "repl:repl_start([cognitive])" prolog/repl.pl -- KB...
    ==

which loads every KB as data (load_kb/1) and adds, in module `user`:

  - rule/4 and kb_meta/2: the facts of the *current* KB, as in its file,
    kept up to date as KBs are loaded and selected, so that
    `rule(Id, C, A, CF)` and `listing(rule/4)` show the knowledge.  They
    are a view: asserting or retracting them changes no decision (edit
    the file and load_kb/1 it again);
  - rules/0, rules/1: the rules of the current (or a named) KB printed as
    clauses, in file order;
  - consult/1 (and `[File]`) of a KB: loaded as data with load_kb/1 and
    its checks, never consulted; a file that is not a KB is consulted as
    usual (it is code);
  - with the cognitive level: mission/0,1 starts a mission on request,
    step/1,2 runs one tick of it.

With piped input, an error is printed instead of entering the debugger.
*/

:- dynamic
    repl_tick_/1,                       % next tick of the REPL's mission
    repl_cognitive_/0,
    repl_dir_/1.

% The toplevel (module user) sees the instinctive level's predicates.
:- user:use_module(instinctive).
:- prolog_load_context(directory, Dir),
   retractall(repl_dir_(_)),
   assertz(repl_dir_(Dir)).

:- multifile
    instinctive:current_kb_hook/1,
    user:prolog_load_file/2,
    prolog:message//1.

%!  repl_start is det.
%!  repl_start(+Options) is det.
%
%   Set up the REPL and load every program argument (after `--`) as a
%   KB.  Options: `cognitive` also loads the cognitive level
%   (prolog/cognitive.pl) into `user`.

repl_start :-
    repl_start([]).

repl_start(Options) :-
    (   stream_property(user_input, tty(true))
    ->  true
    ;   set_prolog_flag(debug_on_error, false)  % piped: print errors, no debugger
    ),
    (   memberchk(cognitive, Options)
    ->  repl_dir_(Dir),
        directory_file_path(Dir, 'cognitive.pl', Cognitive),
        user:use_module(Cognitive),
        assertz(repl_cognitive_)
    ;   true
    ),
    load_kb_arguments,
    print_message(informational, repl(help(Options))).

%   The view user:rule/4 and user:kb_meta/2 of the current KB.

:- dynamic user:rule/4, user:kb_meta/2.

instinctive:current_kb_hook(KB) :-
    retractall(user:rule(_, _, _, _)),
    retractall(user:kb_meta(_, _)),
    (   KB == none
    ->  true
    ;   forall(kb_meta(KB, K, V), assertz(user:kb_meta(K, V))),
        forall(kb_rule(KB, Id, C, A, CF), assertz(user:rule(Id, C, A, CF)))
    ).

%!  rules is det.
%!  rules(+KB) is det.
%
%   Print the rules of the current KB (or of KB) as clauses, in file
%   order, with their CFs as stored (floats).

rules :-
    (   current_kb(KB)
    ->  rules(KB)
    ;   throw(error(no_current_kb, _))
    ).

rules(KB) :-
    (   loaded_kb(KB, File)
    ->  format("% KB ~w (~w)~n", [KB, File]),
        forall(kb_rule(KB, Id, C, A, CF), portray_clause(rule(Id, C, A, CF)))
    ;   existence_error(knowledge_base, KB)
    ).

%   consult/1 of a KB: load it as data.

user:prolog_load_file(Spec, _Options) :-
    strip_module(Spec, _, File),
    atom(File),
    File \== user,
    \+ prolog_load_context(source, _),          % asked for at the toplevel
    catch(absolute_file_name(File, Abs, [file_type(prolog), access(read), file_errors(fail)]),
          _, fail),
    \+ system_file(Abs),
    kb_like_file(Abs),
    !,
    catch(load_kb(Abs), error(kb_invalid(F, Problems), C),
          throw(error(repl(kb_refused(F, Problems)), C))),
    current_kb(Name),
    aggregate_all(count, kb_rule(Name, _, _, _, _), Count),
    print_message(informational, repl(consulted_kb(Name, Count, Abs))).

system_file(Abs) :-
    current_prolog_flag(home, Home),
    sub_atom(Abs, 0, _, _, Home).

%   kb_like_file(+Abs): Abs holds a rule/4 or kb_meta/2 term (or a
%   clause for one): it is meant as a KB, so it is read as one.

kb_like_file(Abs) :-
    kb_terms(Abs, Terms),
    member(term(_, T), Terms),
    nonvar(T),
    (   T = (H :- _)
    ->  true
    ;   H = T
    ),
    nonvar(H),
    ( functor(H, rule, 4) ; functor(H, kb_meta, 2) ),
    !.

%!  mission is det.
%!  mission(+Options) is det.
%
%   With the cognitive level: start (or restart) the mission of agent
%   `repl` with one goal, `goal`, pursued with the KB of Options'
%   goal_kb(KB), else the current KB unless it is an escape KB, else
%   the first loaded KB that is not one.  The escape KB is the loaded
%   KB whose kb_meta(goal, escape), if any, unless Options (the others
%   are those of cognitive:start_mission/3) give escape_kb(E).  The
%   mission has no geometry (no `world` option): the meta-rules that
%   need none apply.  step/1 then ticks it from tick 0.

mission :-
    mission([]).

mission(Options1) :-
    cognitive_loaded,
    must_be(list, Options1),
    (   selectchk(goal_kb(KB), Options1, Options0)
    ->  true
    ;   current_kb(Current), \+ kb_meta(Current, goal, escape)
    ->  KB = Current, Options0 = Options1
    ;   loaded_kb(KB, _), \+ kb_meta(KB, goal, escape)
    ->  Options0 = Options1
    ;   current_kb(KB)
    ->  Options0 = Options1
    ;   throw(error(no_current_kb, _))
    ),
    (   memberchk(escape_kb(_), Options0)
    ->  Options = Options0
    ;   kb_meta(Escape, goal, escape), loaded_kb(Escape, _)
    ->  Options = [escape_kb(Escape)|Options0]
    ;   Options = Options0
    ),
    cognitive:start_mission(repl, [goal(goal, KB)], Options),
    retractall(repl_tick_(_)),
    assertz(repl_tick_(0)),
    (   memberchk(escape_kb(E), Options)
    ->  true
    ;   E = none
    ),
    print_message(informational, repl(mission(KB, E))).

%!  step(+Percept) is det.
%!  step(+Percept, +Situation) is det.
%
%   One tick of the REPL's mission (mission/0): print the command of
%   cognitive:tick/4 and the meta-rules that fired.  The situation is
%   Situation (a list as documented in prolog/cognitive.pl) with
%   tick(T) added, T counting from 0, and defaults for what it does not
%   give: danger_quadrants(0), closest(static), approaching(false),
%   progress(true) and obstacle(direction, north).

step(Percept) :-
    step(Percept, []).

step(Percept, Situation0) :-
    cognitive_loaded,
    (   repl_tick_(T)
    ->  true
    ;   throw(error(repl(no_mission), _))
    ),
    must_be(list, Situation0),
    findall(D, ( member(D, [danger_quadrants(0), closest(static), approaching(false),
                            progress(true), obstacle(direction, north)]),
                 functor(D, Name, Arity), functor(G, Name, Arity),
                 \+ memberchk(G, Situation0)
               ),
            Defaults),
    append([[tick(T)], Situation0, Defaults], Situation),
    percept_warnings(Percept),
    cognitive:tick(repl, Percept, Situation, Command),
    retractall(repl_tick_(_)),
    T1 is T + 1,
    assertz(repl_tick_(T1)),
    print_message(informational, repl(step(T, Command))).

cognitive_loaded :-
    (   repl_cognitive_
    ->  true
    ;   throw(error(repl(no_cognitive), _))
    ).

prolog:message(repl(help(Options))) -->
    [ 'qlkb REPL: decide/4, explain/1, why_not/3, load_kb/1, use_kb/1; rule/4, kb_meta/2 and', nl,
      'listing(rule/4) show the current KB (a view: edit the file and load_kb/1 it to change it);', nl,
      'rules/0 prints its rules; consult/1 of a KB loads it as data (load_kb/1).' ],
    (   { memberchk(cognitive, Options) }
    ->  [ nl, 'Cognitive level: mission/0 starts a mission with the current KB, step(Percept) ticks it.' ]
    ;   []
    ).
prolog:message(repl(consulted_kb(Name, Count, File))) -->
    [ 'consult/1 of a KB: loaded KB ~w (~D rules) from ~w as data, with load_kb/1; nothing in it was run'-
      [Name, Count, File] ].
prolog:message(repl(mission(KB, Escape))) -->
    [ 'mission of agent repl: goal with ~w, escape KB ~w; step(Percept) ticks it'-[KB, Escape] ].
prolog:message(repl(step(T, command(Action, Advance, KB, Rule, CF, Mode, Events)))) -->
    { (   Advance == true
      ->  AdvanceText = ', the KB says the goal is reached'
      ;   AdvanceText = ''
      )
    },
    [ 'tick ~d: ~w (KB ~w, rule ~w, CF ~4f), mode ~q~w'-
      [T, Action, KB, Rule, CF, Mode, AdvanceText] ],
    event_lines(Events).
prolog:message(error(repl(kb_refused(File, Problems)), C)) -->
    prolog:message(error(kb_invalid(File, Problems), C)),
    [ nl, 'consult/1 of a KB: refused; nothing in it was run and it is not loaded (load_kb/1 checks a KB and loads it as data)' ].
prolog:message(error(repl(no_mission), _)) -->
    [ 'No mission in the REPL: start one with mission/0' ].
prolog:message(error(repl(no_cognitive), _)) -->
    [ 'The cognitive level is not loaded: start the REPL with qlkb repl --cognitive' ].

event_lines([]) --> [].
event_lines([event(M, W)|Es]) -->
    [ nl, '    meta-rule ~w: ~w'-[M, W] ],
    event_lines(Es).
