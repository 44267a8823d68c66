:- module(instinctive,
          [ load_kb/1,                  % +File
            load_kb/2,                  % +File, +Name
            load_kb_result/3,           % +File, ?Name, -Result
            load_kb_arguments/0,
            use_kb/1,                   % +Name
            current_kb/1,               % ?Name
            unload_kb/1,                % +Name
            loaded_kb/2,                % ?Name, ?File
            kb_rule/5,                  % ?KB, ?Id, ?Conditions, ?Conclusion, ?CF
            kb_meta/3,                  % ?KB, ?Key, ?Value
            kb_summary/3,               % +KB, -Meta, -Rules
            decide/4,                   % +Facts, -Action, -CF, -RuleId
            decide/5,                   % +KB, +Facts, -Action, -CF, -RuleId
            explain/1,                  % +Facts
            explain/2,                  % +Facts, -Explanation
            explain/3,                  % +KB, +Facts, -Explanation
            why_not/3,                  % +Facts, +RuleId, -Unmet
            why_not/4,                  % +KB, +Facts, +RuleId, -Unmet
            percept_warnings/1          % +Facts
          ]).
:- reexport(kb_reader, [check_kb/2, check_kb/3, lint_kb/5]).
:- use_module(kb_reader, [check_kb/5, exact_file/2, zone/1, quadrant/1, message_string/2]).
:- use_module(library(aggregate), [aggregate_all/3]).
:- use_module(library(apply), [exclude/3, include/3, maplist/3, maplist/4]).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module(library(lists), [append/2, append/3, member/2, nth1/3]).
:- use_module(library(pairs), [pairs_values/2]).
% Arithmetic compiled inline: decide/5's table key is computed every tick,
% and an is/2 call costs some 0.4 us where the compiled form costs nothing.
:- set_prolog_flag(optimise, true).

% Libraries are imported with use_module/2 rather than autoload/2: the
% hook user:prolog_load_file/2 below runs inside load_files/2, and
% autoloading a library from there would re-enter the hook.

/** <module> Instinctive level: certainty-factor rule engine for qlkb

This module is the instinctive level of qlkb.  A Q-learned navigation
policy is written as a knowledge base (KB) of rules with certainty
factors (paper, section 3.4); this module loads such a KB, once
kb_reader.pl has checked it, and decides which behaviour to run for a
percept.  It also exports kb_reader's check_kb/2 and check_kb/3.

A KB file is *data*: kb_reader.pl reads it term by term with
read_term/3 and checks it before anything is stored; nothing in it is
ever called, consulted or compiled.  A KB holds only kb_meta/2 and
rule/4 facts; kb_reader.pl describes them and what is refused.  Rules
may overlap: of the rules that match a percept, the one with the
highest certainty factor fires; among equal CFs the more specific one
(more conditions); among those the first in the file.  That order is
computed once, at load time, into a table indexed on the zone and the
quadrants, so a decision is one indexed lookup and a short scan.

A session at the toplevel:

    ==
    $ swipl prolog/instinctive.pl kbs/goto_ball_500000.pl
    % loaded KB goto_ball_500000 (19 rules) from kbs/goto_ball_500000.pl
    ?- decide([robot(zone, not_safe), target(quadrant, r1),
               obstacle(quadrant, r3)], A, CF, R).
    ==

Files named on the command line after this file (or after the
command-line file that loaded it) are loaded with load_kb/1 through the
hook user:prolog_load_file/2, so that a hostile KB is refused instead of
consulted.  Note that SWI-Prolog treats everything after the first
file as arguments of the program: give options such as `-g Goal` and
`-t halt` *before* the files.
*/

:- dynamic
    kb_source_/2,                       % Name, AbsFile
    kb_rule_/5,                         % Name, Id, Conditions, Conclusion, CF
    kb_meta_/3,                         % Name, Key, Value
    kb_meta_line_/3,                    % Name, Key, Line
    kb_ranked_/5,                       % Name, Zone, TQ, OQ, r(Id,Conds,Action,CF)
    kb_candidates_/5,                   % Name, Zone, TQKey, OQKey, [r(...)]
    kb_sector_key_/2,                   % Name, Sector: a key of kb_candidates_/5
    kb_number_/2,                       % Name, N: the KB's part of kb_decision_/2's keys
    kb_decision_/2,                     % Key, r(Id, Action, CF) or none
    current_kb_/1.                      % Name

:- multifile
    prolog:message//1,
    user:prolog_load_file/2,
    current_kb_hook/1.

%!  current_kb_hook(+Name) is semidet.
%
%   Multifile hook, called after the current KB may have changed (a KB
%   loaded, selected or unloaded), with Name the current KB or `none`.
%   The REPL (prolog/repl.pl) uses it to keep its views rule/4 and
%   kb_meta/2 in step.  Never called when deciding.  An error in a hook
%   is printed as a warning; a failure is ignored.


                 /*******************************
                 *            LOADING           *
                 *******************************/

%!  load_kb(+File) is det.
%
%   Check and load the KB in File under its default name, and make it
%   the current KB.  The default name is the base name of the file
%   without extension, e.g. `goto_ball_500000` for
%   `kbs/goto_ball_500000.pl`, unless another file's KB has that name:
%   then enough of the file's directories are put in front to make it
%   unique (`old/goto_ball_500000`).  See load_kb/2 for errors.

load_kb(File) :-
    load_kb_(File, _Name).

%!  load_kb(+File, +Name) is det.
%
%   Check the KB in File (see check_kb/2) and, if it has no problems,
%   load it as KB Name, replacing any KB of that name, and make it the
%   current KB.  The replacement is atomic: other threads see either
%   the old or the new KB.
%
%   @error  error(kb_invalid(File, Problems), _) if the KB has
%           problems, with Problems as for check_kb/2.  Nothing is
%           changed then: previously loaded KBs and the current KB
%           remain as they were.  The toplevel prints one line
%           `File:Line: Message` per problem.

load_kb(File, Name) :-
    must_be(atom, Name),
    load_kb_(File, Name).

%   load_kb_(+File, ?Name) is det.
%
%   Load File as Name, or under its default name if Name is unbound
%   (and then bind Name).

load_kb_(File, Name) :-
    check_kb(File, Abs, Problems, Rules, Metas),
    (   Problems == []
    ->  (   var(Name)
        ->  kb_default_name(Abs, Name)
        ;   true
        ),
        store_kb(Name, Abs, Rules, Metas)
    ;   throw(error(kb_invalid(File, Problems), _))
    ).

%!  load_kb_result(+File, ?Name, -Result) is det.
%
%   As load_kb/2, but never throws; meant for the Python bridge.
%   Result is `ok` if the KB was loaded and `invalid(Problems)`
%   otherwise, with Problems a list of problem(Line, Message) as for
%   check_kb/2 (Line an integer, Message a string).  An unexpected
%   error, such as a Name that is not an atom, is reported as a single
%   problem on line 0.  If Name is unbound, the default name of
%   load_kb/1 is used and Name is bound to it.

load_kb_result(File, Name, Result) :-
    catch(load_kb_result_(File, Name), Error, true),
    (   var(Error)
    ->  Result = ok
    ;   Error == '$aborted'
    ->  throw(Error)
    ;   Error = error(kb_invalid(_, Problems), _)
    ->  Result = invalid(Problems)
    ;   message_string(Error, Msg),
        Result = invalid([problem(0, Msg)])
    ).

load_kb_result_(File, Name) :-
    (   var(Name)
    ->  true
    ;   must_be(atom, Name)
    ),
    load_kb_(File, Name).

%   kb_default_name(+AbsFile, -Name) is det.
%
%   Name is the base name of AbsFile without its extension, unless a KB
%   of that name is loaded from another file: then the name is prefixed
%   with as many of the file's directories as make it free (e.g.
%   `old/goto_ball_500000`), and at worst it is AbsFile itself.  So two
%   files never share a name, and loading the same file again keeps
%   its name.

kb_default_name(Abs, Name) :-
    file_base_name(Abs, Base),
    file_name_extension(Stem, _, Base),
    file_directory_name(Abs, Dir),
    free_kb_name(Stem, Dir, Abs, Name).

free_kb_name(Candidate, Dir, Abs, Name) :-
    (   \+ ( kb_source_(Candidate, Other), Other \== Abs )
    ->  Name = Candidate
    ;   file_directory_name(Dir, Up),
        file_base_name(Dir, DirBase),
        Up \== Dir,
        DirBase \== ''
    ->  atomic_list_concat([DirBase, /, Candidate], Candidate1),
        free_kb_name(Candidate1, Up, Abs, Name)
    ;   Name = Abs
    ).

store_kb(Name, Abs, Rules, Metas) :-
    kb_index(Rules, Ranked, Table),
    with_mutex(instinctive_kb_store,
               transaction(store_kb_(Name, Abs, Rules, Metas, Ranked, Table))),
    current_kb_changed.

current_kb_changed :-
    (   current_kb_(Name)
    ->  true
    ;   Name = none
    ),
    forall(catch(current_kb_hook(Name), E, (print_message(warning, E), fail)), true).

store_kb_(Name, Abs, Rules, Metas, Ranked, Table) :-
    remove_kb(Name),
    assertz(kb_source_(Name, Abs)),
    forall(member(meta(Line, Key, Value), Metas),
           ( assertz(kb_meta_(Name, Key, Value)),
             assertz(kb_meta_line_(Name, Key, Line))
           )),
    forall(( member(rule(_, Id, Conds, Concl, CF0, _), Rules),
             CF is float(CF0)
           ),
           assertz(kb_rule_(Name, Id, Conds, Concl, CF))),
    forall(member(ranked(Zone, TQ, OQ, Rule), Ranked),
           assertz(kb_ranked_(Name, Zone, TQ, OQ, Rule))),
    forall(member(candidates(Zone, TQ, OQ, Rules1), Table),
           assertz(kb_candidates_(Name, Zone, TQ, OQ, Rules1))),
    forall(( member(candidates(not_safe, S, none, _), Table), kb_reader:sector(S) ),
           assertz(kb_sector_key_(Name, S))),
    store_decisions(Name),
    retractall(current_kb_(_)),
    assertz(current_kb_(Name)).

remove_kb(Name) :-
    retractall(kb_source_(Name, _)),
    retractall(kb_meta_(Name, _, _)),
    retractall(kb_meta_line_(Name, _, _)),
    retractall(kb_rule_(Name, _, _, _, _)),
    retractall(kb_ranked_(Name, _, _, _, _)),
    retractall(kb_candidates_(Name, _, _, _, _)),
    retractall(kb_sector_key_(Name, _)),
    (   retract(kb_number_(Name, N))
    ->  decision_key_range(N, Lo, Hi),
        forall(between(Lo, Hi, K), retractall(kb_decision_(K, _)))
    ;   true
    ),
    retractall(current_kb_(Name)).

%   The decision table
%
%   The percept the reactive level sends every tick for a KB of the
%   paper's abstraction (and for the escape KB) is always the same four
%   facts, [robot(zone, Z), target(quadrant, T), obstacle(quadrant, O),
%   target(direction, D)], of 4 x 4 x 4 x 8 = 512 possible values.  At
%   load time, store_decisions/1 asks matching_rule/3 (the decision)
%   once for each of them and stores the answer under one integer key:
%   decide/5 then finds it with one first-argument lookup
%   (kb_decision_/2) instead of matching rules.  A key for a percept no
%   rule matches holds `none`, so that decide/5 fails as it would have;
%   any other percept (other facts, values or order) is decided by
%   matching rules as ever.  Each KB stored gets a fresh number
%   (kb_number_/2), the first part of its keys, so that a reloaded KB
%   never meets its predecessor's answers.  The table is checked against
%   the rules for every percept of it (prolog/tests/instinctive.plt).

store_decisions(Name) :-
    flag(instinctive_kb_number, N0, N0 + 1),
    N is N0 + 1,
    assertz(kb_number_(Name, N)),
    forall(( zone_index(Z, _), quadrant_index(T, _), quadrant_index(O, _), direction_index(D, _) ),
           ( decision_key(Name, Z, T, O, D, Key),
             (   once(matching_rule(Name, [robot(zone, Z), target(quadrant, T), obstacle(quadrant, O),
                                           target(direction, D)],
                                    r(Id, _, Action, CF)))
             ->  Answer = r(Id, Action, CF)
             ;   Answer = none
             ),
             assertz(kb_decision_(Key, Answer))
           )).

decision_key_range(N, Lo, Hi) :-
    Lo is N * 512, Hi is Lo + 511.

zone_index(safe, 0).
zone_index(not_safe, 1).
zone_index(victory, 2).
zone_index(collision, 3).

quadrant_index(r1, 0).
quadrant_index(r2, 1).
quadrant_index(r3, 2).
quadrant_index(r4, 3).

direction_index(north, 0).
direction_index(northeast, 1).
direction_index(east, 2).
direction_index(southeast, 3).
direction_index(south, 4).
direction_index(southwest, 5).
direction_index(west, 6).
direction_index(northwest, 7).

%   In decision_key/6 the three tables are compiled as chains of
%   unifications with their atoms (the values are atoms already), which
%   cost less than a call of each table: the same answers, the same
%   failure for an atom that is no key.

goal_expansion(index_of(Table, Value, Index), Chain) :-
    findall(V-I, call(Table, V, I), Pairs),
    index_chain(Pairs, Value, Index, Chain).

index_chain([V-I], X, J, ( X = V, J = I )) :-
    !.
index_chain([V-I|Pairs], X, J, ( X = V -> J = I ; Chain )) :-
    index_chain(Pairs, X, J, Chain).

%   decision_key(+KB, +Zone, +TQ, +OQ, +Direction, -Key) is semidet:
%   the key of the percept's answer; fails if KB has no table or a value
%   is not one the table holds.

decision_key(KB, Z, T, O, D, Key) :-
    atom(Z), atom(T), atom(O), atom(D),
    kb_number_(KB, N),
    index_of(zone_index, Z, A),
    index_of(quadrant_index, T, B),
    index_of(quadrant_index, O, C),
    index_of(direction_index, D, E),
    Key is (((N * 4 + A) * 4 + B) * 4 + C) * 8 + E.

%   kb_index(+Rules, -Ranked, -Table) is det.
%
%   Ranked holds the rules in decision order, as
%   ranked(Zone, TQ, OQ, r(Id, Conds, Action, CF)), where TQ and OQ are
%   variables for rules that do not test them: highest CF first; among
%   equal CFs, the more specific rule (more conditions) first; among
%   those, KB (file) order.  Table holds, for every zone and every
%   target and obstacle quadrant key (a quadrant or `none` for a
%   percept without one), the ranked rules that can possibly match such
%   a percept, so that the first of them whose conditions hold is the
%   decision: the order is computed here, once, at load time, and a
%   decision is one indexed lookup and a short scan (one rule for a KB
%   with one rule per state).  CFs are stored as floats.

kb_index(Rules, Ranked, Table) :-
    findall(k(NegCF, NegSpec, N)-ranked(Zone, TQ, OQ, r(Id, Conds, Action, CF)),
            ( nth1(N, Rules, rule(_, Id, Conds, robot(action, Action), CF0,
                                  key(Zone, TQ0, OQ0))),
              CF is float(CF0),
              NegCF is -CF,
              length(Conds, Spec),
              NegSpec is -Spec,
              index_value(TQ0, TQ),
              index_value(OQ0, OQ)
            ),
            Keyed),
    keysort(Keyed, Sorted),                     % keys are unique: N is the file position
    pairs_values(Sorted, Ranked),
    direction_keys(Ranked, Keys),
    findall(candidates(Zone, TQ, OQ, Candidates),
            ( zone(Zone),
              member(TQ, Keys),
              member(OQ, Keys),
              findall(Rule, ( member(ranked(Zone, TQ1, OQ1, Rule), Ranked),
                              key_matches(TQ1, TQ),
                              key_matches(OQ1, OQ)
                            ),
                      Candidates)
            ),
            Table).

index_value(any, _) :- !.
index_value(Q, Q).

quadrant_key(Q) :- quadrant(Q).
quadrant_key(none).

%   direction_keys(+Ranked, -Keys) is det.
%
%   The keys of the candidate table for the target's and the obstacle's
%   direction: the quadrants and `none`, then the sectors (s1..s8) that
%   rules of a KB of 8 sectors test.  A KB of the paper's abstraction
%   has the quadrant keys only.

direction_keys(Ranked, Keys) :-
    findall(Q, quadrant_key(Q), Keys0),
    findall(S, ( member(ranked(_, T, O, _), Ranked),
                 member(S, [T, O]),
                 atom(S),
                 kb_reader:sector(S)
               ),
            Ss0),
    sort(Ss0, Ss),
    append(Keys0, Ss, Keys).

key_matches(RuleQ, _) :-
    var(RuleQ),
    !.
key_matches(Q, Q).

%!  use_kb(+Name) is det.
%
%   Make the loaded KB Name the current KB.
%
%   @error existence_error(knowledge_base, Name) if Name is not loaded.

use_kb(Name) :-
    must_be(atom, Name),
    known_kb(Name),
    with_mutex(instinctive_kb_store,
               transaction(( retractall(current_kb_(_)),
                             assertz(current_kb_(Name))
                           ))),
    current_kb_changed.

%!  current_kb(?Name) is semidet.
%
%   Name is the current KB, the one used by decide/4, explain/1,2 and
%   why_not/3.  Fails if no KB is current.

current_kb(Name) :-
    current_kb_(Name0),
    Name = Name0.

%!  unload_kb(+Name) is det.
%
%   Remove the KB Name.  If it was the current KB, no KB is current
%   afterwards.
%
%   @error existence_error(knowledge_base, Name) if Name is not loaded.

unload_kb(Name) :-
    must_be(atom, Name),
    known_kb(Name),
    with_mutex(instinctive_kb_store, transaction(remove_kb(Name))),
    current_kb_changed.

%!  loaded_kb(?Name, ?File) is nondet.
%
%   KB Name is loaded from File, an absolute file name.

loaded_kb(Name, File) :-
    kb_source_(Name, File).

%!  kb_rule(?KB, ?Id, ?Conditions, ?Conclusion, ?CF) is nondet.
%
%   The rules of the loaded KBs, in KB (file) order.  Conclusion is
%   robot(action, A), and shares variables with Conditions as in the
%   file.  CF is a float.

kb_rule(KB, Id, Conditions, Conclusion, CF) :-
    kb_rule_(KB, Id, Conditions, Conclusion, CF).

%!  kb_meta(?KB, ?Key, ?Value) is nondet.
%
%   The kb_meta(Key, Value) facts of the loaded KBs, in file order.

kb_meta(KB, Key, Value) :-
    kb_meta_(KB, Key, Value).

known_kb(Name) :-
    (   kb_source_(Name, _)
    ->  true
    ;   existence_error(knowledge_base, Name)
    ).

the_current_kb(Name) :-
    (   current_kb_(Name0)
    ->  Name = Name0
    ;   throw(error(no_current_kb, _))
    ).


                 /*******************************
                 *           DECIDING           *
                 *******************************/

%!  kb_summary(+KB, -Meta, -Rules) is det.
%
%   The loaded KB as flat data, for programs: Meta is the list of
%   meta(Key, Value, Line) in file order, Line the line of the fact in
%   the file; Rules the list of
%   rule(Id, Zone, Target, Obstacle, Action, CF, Direction, Conditions,
%   Other) in file order, with Target and Obstacle the quadrant (r1..r4)
%   or sector (s1..s8) the rule tests and `none` for one it does not
%   test, `target_direction` for an action taken from
%   target(direction, X), Direction the fixed target direction the rule
%   tests (`none` if it tests none, or tests it with a variable),
%   Conditions the number of its conditions (its specificity) and Other
%   the list of its conditions on the other features of the KB's
%   abstraction, as written (obstacle(ring, near),
%   obstacle(motion, approaching), obstacle2(sector, s5),
%   obstacle(side, left)).

kb_summary(KB, Meta, Rules) :-
    known_kb(KB),
    findall(meta(K, V, Line), ( kb_meta(KB, K, V), kb_meta_line_(KB, K, Line) ), Meta),
    findall(rule(Id, Zone, TQ, OQ, Action, CF, Dir, N, Other),
            ( kb_rule(KB, Id, Conds, robot(action, A), CF),
              summary_condition(Conds, robot(zone, Zone), none),
              summary_direction(Conds, target, TQ),
              summary_direction(Conds, obstacle, OQ),
              include(other_feature_condition, Conds, Other),
              (   member(target(direction, D), Conds), atom(D)
              ->  Dir = D
              ;   Dir = none
              ),
              length(Conds, N),
              (   var(A)
              ->  Action = target_direction
              ;   Action = A
              )
            ),
            Rules).

summary_direction(Conds, Object, Value) :-
    (   member(C, Conds),
        compound(C),
        C =.. [Object, Attribute, Value0],
        ( Attribute == quadrant ; Attribute == sector )
    ->  Value = Value0
    ;   Value = none
    ).

other_feature_condition(C) :-
    compound(C),
    (   C = obstacle(ring, _)
    ;   C = obstacle(motion, _)
    ;   C = obstacle2(_, _)
    ;   C = obstacle(side, _)
    ),
    !.

summary_condition(Conds, Pattern, Default) :-
    (   member(C, Conds), C = Pattern
    ->  true
    ;   arg(2, Pattern, Default)
    ).

%!  decide(+Facts, -Action, -CF, -RuleId) is semidet.
%
%   As decide/5, using the current KB.  Meant for people (the REPL):
%   it first prints a warning for each fact of Facts that no rule can
%   ever match, such as `robot(zone, notsafe)` (an unknown zone) or
%   `robot(zon, safe)` (an unknown kind of fact), so that a typo is not
%   just `false`.  decide/5, which programs call every tick, does not.
%
%   @error error(no_current_kb, _) if no KB is current.

decide(Facts, Action, CF, RuleId) :-
    the_current_kb(KB),
    percept_warnings(Facts),
    decide(KB, Facts, Action, CF, RuleId).

%!  decide(+KB, +Facts, -Action, -CF, -RuleId) is semidet.
%
%   Decide the Action for the percept Facts with the rules of KB.
%   Facts is a list of ground facts such as
%
%       ==
%       [ robot(zone, not_safe), target(quadrant, r1),
%         obstacle(quadrant, r3), target(direction, east) ]
%       ==
%
%   A rule matches if each of its conditions unifies with a member of
%   Facts (so X in `target(direction, X)` is bound to the target
%   direction).  Of the matching rules, the one with the highest CF
%   wins; among rules of equal CF the more specific one (the one with
%   more conditions) wins, and among those the one that comes first in
%   the KB file.  Action is
%   the action of its conclusion, CF its certainty factor (a float) and
%   RuleId its id.  Fails if no rule matches.  Leaves no choicepoint.
%
%   This is the only place where decisions are made; explain/2
%   reports the same winner.
%
%   @error existence_error(knowledge_base, KB) if KB is not loaded.
%   @error type_error(list, Facts) if Facts is not a proper list.

decide(KB, Facts, Action, CF, RuleId) :-
    (   Facts = [robot(zone, Z), target(quadrant, T), obstacle(quadrant, O), target(direction, D)],
        decision_key(KB, Z, T, O, D, Key)   % the percept of every tick: its answer stored at load
    ->  kb_decision_(Key, r(RuleId0, Action0, CF0))
    ;   (   is_list(Facts)              % without must_be/2's type dispatch
        ->  true
        ;   must_be(list, Facts)
        ),
        known_kb(KB),
        once(matching_rule(KB, Facts, r(RuleId0, _, Action0, CF0)))
    ),
    Action = Action0,
    CF = CF0,
    RuleId = RuleId0.

%   matching_rule(+KB, +Facts, -Rule) is nondet.
%
%   Rule = r(Id, Conds, Action, CF) is a rule of KB whose conditions
%   hold in Facts (Conds and Action instantiated by the match).  Rules
%   are enumerated in decision order, so the first solution is the
%   decision.

matching_rule(KB, Facts, Rule) :-
    candidate_rule(KB, Facts, Rule),
    Rule = r(_, Conds, _, _),
    once(conditions_hold(Conds, Facts)).

conditions_hold([], _).
conditions_hold([Cond|Conds], Facts) :-
    member(Cond, Facts),
    conditions_hold(Conds, Facts).

%   candidate_rule(+KB, +Facts, -Rule) is nondet.
%
%   The rules that may match Facts, in decision order.  Every rule
%   tests exactly one zone, and not_safe rules one target and one
%   obstacle quadrant, so a percept with one zone and at most one fact
%   for each quadrant selects a short candidate list from the table.
%   Other percepts (several zones, unbound values) scan the ranked
%   rules, narrowed by clause indexing on what is known.

candidate_rule(KB, [robot(zone, Zone), target(quadrant, T), obstacle(quadrant, O), target(direction, _)], Rule) :-
    % the percept as the reactive level sends it, every tick: the keys
    % percept_key/3 would find, without filtering the facts three times
    atom(Zone), atom(T), atom(O),
    !,
    percept_quadrant(T, TQ),
    percept_quadrant(O, OQ),
    kb_candidates_(KB, Zone, TQ, OQ, Candidates),
    member(Rule, Candidates).
candidate_rule(KB, [robot(zone, Zone), target(A, T), obstacle(A, O)|Rest], Rule) :-
    % the percept the reactive level sends for a KB of another
    % abstraction: the zone, the target's and the obstacle's sector (or
    % quadrant), then the other features and the target direction only;
    % the keys the general clause would find, looked up directly
    atom(Zone), atom(T), atom(O),
    direction_attribute(A),
    other_features(Rest),
    !,
    direction_key(A, KB, T, TQ),
    direction_key(A, KB, O, OQ),
    kb_candidates_(KB, Zone, TQ, OQ, Candidates),
    member(Rule, Candidates).
candidate_rule(KB, Facts, Rule) :-
    percept_key(Facts, robot(zone, _), Zone),
    percept_direction_key(KB, Facts, target, TQ),
    percept_direction_key(KB, Facts, obstacle, OQ),
    (   ground(Zone-TQ-OQ)
    ->  kb_candidates_(KB, Zone, TQ, OQ, Candidates),
        member(Rule, Candidates)
    ;   kb_ranked_(KB, Zone, TQ, OQ, Rule)
    ).

%   percept_key(+Facts, +Pattern, -Key) is det.
%
%   Key is the value V of Pattern = f(Arg, V) if exactly one fact in
%   Facts unifies with Pattern and V is an atom; `none` if no fact
%   unifies with Pattern; otherwise unbound (unknown).  For quadrants,
%   an atom that is not a quadrant is `none` too: only rules that do not
%   test the quadrant can match.

percept_key(Facts, Pattern, Key) :-
    include(unifiable_fact(Pattern), Facts, Matching),
    (   Matching == []
    ->  Key = none
    ;   Matching = [Fact],
        arg(2, Fact, Value),
        atom(Value)
    ->  (   Pattern = robot(zone, _)
        ->  Key = Value
        ;   quadrant(Value)
        ->  Key = Value
        ;   Key = none
        )
    ;   true
    ).

%   percept_direction_key(+KB, +Facts, +Object, -Key) is det.
%
%   The table key of Object's (target or obstacle) direction in Facts:
%   percept_key/3 of Object(quadrant, _) when no fact unifies with
%   Object(sector, _) (the paper's percept, as ever); else, when no fact
%   unifies with Object(quadrant, _), the sector V of the one fact
%   Object(sector, V) if it is a key of KB's table, `none` if it is not
%   (only rules that test no sector can match) or if there is no such
%   fact; otherwise unbound (unknown).

percept_direction_key(KB, Facts, Object, Key) :-
    Quadrant =.. [Object, quadrant, _],
    Sector =.. [Object, sector, _],
    (   \+ ( member(F, Facts), unifiable_fact(Sector, F) )
    ->  percept_key(Facts, Quadrant, Key)
    ;   \+ ( member(F, Facts), unifiable_fact(Quadrant, F) )
    ->  include(unifiable_fact(Sector), Facts, Matching),
        (   Matching = [Fact],
            arg(2, Fact, Value),
            atom(Value)
        ->  (   kb_sector_key_(KB, Value)
            ->  Key = Value
            ;   Key = none
            )
        ;   true
        )
    ;   true
    ).

direction_attribute(quadrant).
direction_attribute(sector).

%   other_features(+Facts): every fact is one of the features that are
%   not table keys (the ring, the motion, the second obstacle, the side) or the
%   target direction, so no fact of Facts bears on the keys.

other_features([]).
other_features([F|Fs]) :-
    other_feature(F),
    other_features(Fs).

other_feature(obstacle(ring, _)).
other_feature(obstacle(motion, _)).
other_feature(obstacle2(_, _)).
other_feature(obstacle(side, _)).
other_feature(target(direction, _)).

direction_key(quadrant, _, Value, Key) :-
    percept_quadrant(Value, Key).
direction_key(sector, KB, Value, Key) :-
    (   kb_sector_key_(KB, Value)
    ->  Key = Value
    ;   Key = none
    ).

percept_quadrant(Value, Key) :-
    (   quadrant(Value)
    ->  Key = Value
    ;   Key = none
    ).

unifiable_fact(Pattern, Fact) :-
    \+ Pattern \= Fact.


                 /*******************************
                 *          EXPLAINING          *
                 *******************************/

%!  explain(+Facts) is det.
%
%   Print, for the current KB, which rule decide/4 fires for Facts and
%   why: each condition with the percept fact that satisfied it, the
%   CF, the other rules that also matched and why each lost (a lower
%   CF; the same CF and fewer conditions; or the same CF and conditions
%   and later in the file), and the KB used.
%
%   @error error(no_current_kb, _) if no KB is current.

explain(Facts) :-
    explain(Facts, Explanation),
    phrase(explanation_lines(Explanation), Lines, [nl]),
    print_message_lines(current_output, '', Lines).

%!  explain(+Facts, -Explanation) is det.
%
%   Explanation describes the decision of the current KB for Facts.
%   It is a term
%
%       explanation(KB, Winner, Losers)
%
%   where KB is the name of the KB, Winner is `none` if no rule
%   matches and otherwise a term
%
%       match(RuleId, Action, CF, Support)
%
%   for the rule that decide/4 fires, and Losers is a list of match/4
%   terms for the other matching rules, in decision order (highest CF
%   first, then more conditions, then KB order; explain/1 prints why
%   each lost: lower CF, less specific, or later in the file).
%   Support is a list of
%   met(Condition, Fact), one per condition of the rule in rule order:
%   Condition as written in the KB (it may hold a variable, as
%   `target(direction, _)`) and Fact the member of Facts that
%   satisfied it.  Action and CF are as for decide/5.
%
%   @error error(no_current_kb, _) if no KB is current.

explain(Facts, Explanation) :-
    the_current_kb(KB),
    percept_warnings(Facts),
    explain(KB, Facts, Explanation).

%!  explain(+KB, +Facts, -Explanation) is det.
%
%   As explain/2, using KB instead of the current KB.

explain(KB, Facts, explanation(KB, Winner, Losers)) :-
    must_be(list, Facts),
    known_kb(KB),
    findall(Match, rule_match(KB, Facts, Match), Matches),
    (   Matches = [Winner|Losers]
    ->  true
    ;   Winner = none,
        Losers = []
    ).

rule_match(KB, Facts, match(Id, Action, CF, Support)) :-
    matching_rule(KB, Facts, r(Id, Conds, Action, CF)),
    once(kb_rule_(KB, Id, Conds0, _, _)),
    maplist(condition_support, Conds0, Conds, Support).

condition_support(Condition, Fact, met(Condition, Fact)).

%!  why_not(+Facts, +RuleId, -Unmet) is det.
%
%   Unmet is the list of conditions of rule RuleId of the current KB
%   that no member of Facts satisfies, in rule order.  Each condition
%   is tested on its own.  Unmet is `[]` if the rule matches (which
%   does not mean that it fires: see explain/2).
%
%   @error error(no_current_kb, _) if no KB is current.
%   @error existence_error(kb_rule, RuleId) if the KB has no such rule.

why_not(Facts, RuleId, Unmet) :-
    the_current_kb(KB),
    percept_warnings(Facts),
    why_not(KB, Facts, RuleId, Unmet).

%!  why_not(+KB, +Facts, +RuleId, -Unmet) is det.
%
%   As why_not/3, using KB instead of the current KB.

why_not(KB, Facts, RuleId, Unmet) :-
    must_be(list, Facts),
    known_kb(KB),
    (   kb_rule_(KB, RuleId, Conds, _, _)
    ->  exclude(condition_met(Facts), Conds, Unmet)
    ;   existence_error(kb_rule, RuleId)
    ).

condition_met(Facts, Cond) :-
    \+ \+ memberchk(Cond, Facts).

%!  percept_warnings(+Facts) is det.
%
%   Print a warning for each member of Facts that no rule of any KB can
%   match: a zone, quadrant or direction that is not in the vocabulary
%   (kb_reader.pl), or a fact of another form.  Unbound facts and
%   values are left alone; a Facts that is not a list is left to the
%   caller's type check.

percept_warnings(Facts) :-
    (   is_list(Facts)
    ->  forall(( member(Fact, Facts),
                 unknown_fact(Fact, Why)
               ),
               print_message(warning, instinctive(unknown_fact(Fact, Why))))
    ;   true
    ).

unknown_fact(Fact, Why) :-
    nonvar(Fact),
    (   Fact = robot(zone, Z)
    ->  atom(Z), \+ zone(Z), Why = zone
    ;   Fact = target(quadrant, Q)
    ->  atom(Q), \+ quadrant(Q), Why = quadrant
    ;   Fact = obstacle(quadrant, Q)
    ->  atom(Q), \+ quadrant(Q), Why = quadrant
    ;   Fact = target(direction, D)
    ->  atom(D), \+ kb_reader:compass_action(D), Why = direction
    ;   ( Fact = target(sector, S) ; Fact = obstacle(sector, S) )
    ->  atom(S), \+ kb_reader:sector(S), Why = sector
    ;   Fact = obstacle(ring, R)
    ->  atom(R), \+ kb_reader:ring_name(R), Why = ring
    ;   Fact = obstacle(motion, M)
    ->  atom(M), \+ kb_reader:motion_name(M), Why = motion
    ;   Fact = obstacle(side, D)
    ->  atom(D), \+ kb_reader:side_name(D), Why = side
    ;   Fact = obstacle2(quadrant, Q)
    ->  atom(Q), Q \== none, \+ quadrant(Q), Why = quadrant
    ;   Fact = obstacle2(sector, S)
    ->  atom(S), S \== none, \+ kb_reader:sector(S), Why = sector
    ;   Why = form
    ).


                 /*******************************
                 *      COMMAND-LINE HOOK       *
                 *******************************/

%   user:prolog_load_file(+Spec, +Options)
%
%   Plain `swipl prolog/instinctive.pl kbs/x.pl` consults kbs/x.pl,
%   which would run a hostile KB's directives.  This hook loads files
%   that are named on the command line after this file (or after the
%   command-line file that loaded this file) with load_kb/1 instead,
%   printing a banner or the problems, and succeeds so that they are
%   not consulted.  It does not act on any other load.

user:prolog_load_file(Spec, _Options) :-
    strip_module(Spec, _, File),
    command_line_kb(File, Abs),
    !,
    load_command_line_kb(File, Abs).

command_line_kb(File, Abs) :-
    ground(File),
    command_line_kb_files(KBFiles),
    argument_file(File, Abs),
    memberchk(Abs, KBFiles).

%   argument_file(+Arg, -Abs) is semidet.
%
%   Abs is the file a command-line argument names: the file exactly as
%   given if there is one (also a FIFO or device, which load_kb/1 then
%   refuses), else the Prolog file SWI-Prolog would consult for it
%   (e.g. x.pl for x).  With both `x` and `x.pl` present, `x` is the
%   KB, as everywhere else in qlkb.

argument_file(Arg, Abs) :-
    (   exact_file(Arg, Abs0)
    ->  Abs = Abs0
    ;   catch(absolute_file_name(Arg, Abs,
                                 [ file_type(prolog),
                                   access(exist),
                                   file_errors(fail)
                                 ]),
              _, fail)
    ).

%   command_line_kb_files(-Files) is semidet.
%
%   Files are the absolute names of the files on the command line after
%   this file or after the command-line file that loaded it.  Fails if
%   there are none, which is the common case (e.g. a library load).

command_line_kb_files(Files) :-
    current_prolog_flag(os_argv, Argv),
    module_property(instinctive, file(Self)),
    load_ancestors(Self, Loaders),
    argv_files(Argv, ArgFiles),
    append(_, [Loader|Files], ArgFiles),
    memberchk(Loader, Loaders),
    !,
    Files \== [].

%   load_ancestors(+File, -Files) is det.
%
%   Files is File and the files that (transitively) loaded it.

load_ancestors(File, Files) :-
    load_ancestors([File], [], Files).

load_ancestors([], Seen, Seen).
load_ancestors([File|Queue], Seen, Files) :-
    (   memberchk(File, Seen)
    ->  load_ancestors(Queue, Seen, Files)
    ;   findall(Parent,
                source_file_property(File, load_context(_, Parent:_, _)),
                Parents),
        append(Queue, Parents, Queue1),
        load_ancestors(Queue1, [File|Seen], Files)
    ).

%   argv_files(+Argv, -Files) is det.
%
%   Absolute names of the command-line arguments that are existing
%   Prolog files.

argv_files([], []).
argv_files([Arg|Args], Files) :-
    (   argument_file(Arg, Abs)
    ->  Files = [Abs|Files1]
    ;   Files = Files1
    ),
    argv_files(Args, Files1).

%!  load_kb_arguments is det.
%
%   Load every program argument (the arguments after `--`, flag argv)
%   as a KB file, exactly as named, printing a banner or the problems
%   for each:
%
%       ==
%       swipl -g instinctive:load_kb_arguments prolog/instinctive.pl -- KB...
%       ==
%
%   `qlkb repl` runs prolog/repl.pl, whose repl_start/1 calls this.
%
%   SWI-Prolog itself only loads command-line files that end in .pl;
%   after `--` it loads none, so each KB is loaded as data here, by its
%   exact name, whatever its extension.

load_kb_arguments :-
    current_prolog_flag(argv, Args),
    forall(member(Arg, Args), load_command_line_kb(Arg, Arg)).

load_command_line_kb(File, Abs) :-
    catch(load_kb_(Abs, Name), Error, true),
    (   var(Error)
    ->  aggregate_all(count, kb_rule_(Name, _, _, _, _), Count),
        print_message(informational, instinctive(kb_loaded(Name, Count, File)))
    ;   print_message(error, Error)
    ).


                 /*******************************
                 *           MESSAGES           *
                 *******************************/

prolog:message(error(kb_invalid(File, Problems), _)) -->
    problem_lines(Problems, File).
prolog:message(error(no_current_kb, _)) -->
    [ 'No current KB; load one with load_kb/1 or select one with use_kb/1' ].
prolog:message(instinctive(unknown_fact(Fact, Why))) -->
    [ '~W in the percept matches no rule: '-[Fact, [quoted(true), spacing(next_argument)]] ],
    unknown_fact_hint(Why).
prolog:message(instinctive(kb_loaded(Name, Count, File))) -->
    [ 'loaded KB ~w (~D rules) from ~w'-[Name, Count, File] ].

unknown_fact_hint(zone) -->
    [ 'the zones are safe, not_safe, victory and collision' ].
unknown_fact_hint(quadrant) -->
    [ 'the quadrants are r1, r2, r3 and r4' ].
unknown_fact_hint(direction) -->
    [ 'the directions are the compass actions north, northeast, ..., northwest' ].
unknown_fact_hint(sector) -->
    [ 'the sectors are s1, ..., s8 (and none for obstacle2)' ].
unknown_fact_hint(ring) -->
    [ 'the rings are near, middle and far' ].
unknown_fact_hint(motion) -->
    [ 'the motions are approaching, receding and static' ].
unknown_fact_hint(side) -->
    [ 'the sides are left and right' ].
unknown_fact_hint(form) -->
    [ 'the facts are robot(zone, Z), target(quadrant, Q), obstacle(quadrant, Q) and target(direction, D), and with other abstractions target(sector, S), obstacle(sector, S), obstacle(ring, R), obstacle(motion, M), obstacle2(quadrant|sector, V) and obstacle(side, D)' ].

problem_lines([], _) -->
    [].
problem_lines([problem(Line, Msg)|Problems], File) -->
    [ '~w:~d: ~w'-[File, Line, Msg] ],
    (   { Problems == [] }
    ->  []
    ;   [ nl ],
        problem_lines(Problems, File)
    ).

explanation_lines(explanation(KB, none, _)) -->
    !,
    kb_line(KB),
    [ nl, 'No rule matches.' ].
explanation_lines(explanation(KB, Winner, Losers)) -->
    kb_line(KB),
    [ nl ],
    match_lines(Winner, 'fired'),
    (   { Losers == [] }
    ->  [ nl, 'No other rule matched.' ]
    ;   [ nl, 'Also matched, and lost (highest CF wins, then more conditions, then file order):' ],
        loser_lines(Losers, Winner)
    ).

kb_line(KB) -->
    { (   kb_source_(KB, File)
      ->  true
      ;   File = '?'
      )
    },
    [ 'KB ~w (~w)'-[KB, File] ].

match_lines(match(Id, Action, CF, Support), Verb) -->
    [ 'Rule ~w ~w: robot(action, ~q) with CF ~4f'-[Id, Verb, Action, CF] ],
    support_lines(Support).

support_lines([]) -->
    [].
support_lines([met(Condition, Fact)|Support]) -->
    { copy_term(Condition, Shown),
      numbervars(Shown, 0, _),
      Options = [quoted(true), numbervars(true), spacing(next_argument)]
    },
    [ nl, '    ~W  satisfied by  ~W'-[Shown, Options, Fact, Options] ],
    support_lines(Support).

loser_lines([], _) -->
    [].
loser_lines([Loser|Losers], Winner) -->
    { Loser = match(Id, Action, CF, _),
      loss_reason(Loser, Winner, Why)
    },
    [ nl, '  ~w: robot(action, ~q) with CF ~4f (~w)'-[Id, Action, CF, Why] ],
    loser_lines(Losers, Winner).

%!  loss_reason(+Loser, +Winner, -Why) is det.
%
%   Why (an atom) says why the matching rule Loser lost to Winner, both
%   match/4 terms of explain/2: a lower CF, the same CF and fewer
%   conditions (less specific), or the same CF and conditions and a
%   later place in the KB file.

loss_reason(match(_, _, CF, Support), match(_, _, WCF, WSupport), Why) :-
    length(Support, N),
    length(WSupport, WN),
    (   CF < WCF
    ->  format(atom(Why), 'lower CF than ~4f', [WCF])
    ;   N < WN
    ->  format(atom(Why), 'same CF, less specific: ~d conditions against ~d', [N, WN])
    ;   Why = 'same CF and conditions, later in the KB file'
    ).
