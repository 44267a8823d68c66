/*  Tests for the instinctive engine (prolog/instinctive.pl).

    Run from any directory with

        swipl -g run_tests -t halt prolog/tests/test_instinctive.plt

    Fixtures are in fixtures/ next to this file.  Files that must not
    exist (targets of hostile directives) and files too large to keep
    as fixtures are created in the temporary directory at test time.
*/

:- module(test_instinctive, []).

:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(readutil)).
:- use_module(library(process)).
:- use_module('../instinctive').

:- dynamic test_dir/1.

:- prolog_load_context(directory, Dir),
   retractall(test_dir(_)),
   assertz(test_dir(Dir)).


                 /*******************************
                 *           HELPERS            *
                 *******************************/

fixture(Name, Path) :-
    test_dir(Dir),
    atomic_list_concat([Dir, '/fixtures/', Name, '.pl'], Path).

engine_file(Path) :-
    test_dir(Dir),
    atomic_list_concat([Dir, '/../instinctive.pl'], Path0),
    absolute_file_name(Path0, Path).

unload_all_kbs :-
    forall(loaded_kb(Name, _), unload_kb(Name)).

load_fixture(Name) :-
    fixture(Name, Path),
    load_kb(Path).

approx(X, Y) :-
    abs(X - Y) < 1.0e-6.

%   has_problem(+Problems, +Line, +Substring)

has_problem(Problems, Line, Sub) :-
    member(problem(Line, Msg), Problems),
    sub_string(Msg, _, _, _, Sub),
    !.

well_formed_problems(Problems) :-
    must_be(list, Problems),
    forall(member(P, Problems),
           ( P = problem(Line, Msg), integer(Line), Line >= 0, string(Msg) )),
    msort_lines(Problems).

msort_lines(Problems) :-
    findall(L, member(problem(L, _), Problems), Lines),
    msort(Lines, Lines).

%   with_tmp_kb(+Lines, -File, :Goal)
%
%   Write Lines (a list of strings) to a fresh .pl file and run Goal.

:- meta_predicate with_tmp_kb(+, -, 0).

with_tmp_kb(Lines, File, Goal) :-
    setup_call_cleanup(
        write_tmp_kb(Lines, File),
        Goal,
        delete_file(File)).

write_tmp_kb(Lines, File) :-
    tmp_file_stream(File, Out, [extension(pl), encoding(utf8)]),
    forall(member(Line, Lines), format(Out, "~w~n", [Line])),
    close(Out).

valid_lines(Lines) :-
    fixture(valid, Path),
    read_file_to_string(Path, String, []),
    split_string(String, "\n", "", Lines0),
    exclude(==(""), Lines0, Lines).

%   fresh_target(-Path): a path in the temporary directory that does
%   not exist.

fresh_target(Path) :-
    tmp_file(qlkb_pwned, Path),
    \+ exists_file(Path).

%   hostile_lines(+Target, -Lines): a valid KB with directives that
%   create Target if they run.

hostile_lines(Target, Lines) :-
    valid_lines(Valid),
    format(string(D1), ":- shell('touch ~w').", [Target]),
    format(string(D2), ":- initialization(shell('touch ~w')).", [Target]),
    format(string(D3), "?- open('~w', write, S), close(S).", [Target]),
    format(string(D4), "rule(x, [], robot(action, stop), 0.5) :- shell('touch ~w').",
           [Target]),
    append([[D1, D2, D3, D4], Valid], Lines).

%   swipl(+Args, -Output, -Status)
%
%   Run a fresh swipl with Args and no standard input; Output is what
%   it wrote to stdout and stderr.

swipl(Args, Output, Status) :-
    current_prolog_flag(executable, Exe),
    process_create(Exe, Args,
                   [ stdin(null),
                     stdout(pipe(Out)),
                     stderr(pipe(Err)),
                     process(Pid)
                   ]),
    read_string(Out, _, StdOut),
    read_string(Err, _, StdErr),
    close(Out),
    close(Err),
    process_wait(Pid, Status),
    string_concat(StdOut, StdErr, Output).

%   The expected decisions of fixtures/valid.pl.

valid_state_action(r1, r1, east,      rule_1,  0.84).
valid_state_action(r1, r2, north,     rule_2,  0.78).
valid_state_action(r1, r3, northeast, rule_3,  0.91).
valid_state_action(r1, r4, northwest, rule_4,  0.66).
valid_state_action(r2, r1, south,     rule_5,  0.72).
valid_state_action(r2, r2, west,      rule_6,  0.81).
valid_state_action(r2, r3, northwest, rule_7,  0.69).
valid_state_action(r2, r4, southwest, rule_8,  0.88).
valid_state_action(r3, r1, southwest, rule_9,  0.75).
valid_state_action(r3, r2, southeast, rule_10, 0.64).
valid_state_action(r3, r3, south,     rule_11, 0.83).
valid_state_action(r3, r4, west,      rule_12, 0.70).
valid_state_action(r4, r1, southeast, rule_13, 0.79).
valid_state_action(r4, r2, northeast, rule_14, 0.86).
valid_state_action(r4, r3, east,      rule_15, 0.73).
valid_state_action(r4, r4, north,     rule_16, 0.68).

compass(D) :-
    member(D, [north, northeast, east, southeast,
               south, southwest, west, northwest]).

%   reference_decide(+KB, +Facts, -Action, -CF, -Id)
%
%   The specification of decide/5, without any indexing: scan all
%   rules in KB order and keep the first with the highest CF and, among
%   those, the most conditions.

reference_decide(KB, Facts, Action, CF, Id) :-
    findall(CF0/N-(Id0-Action0),
            ( kb_rule(KB, Id0, Conds, robot(action, Action0), CF0),
              once(all_hold(Conds, Facts)),
              length(Conds, N)
            ),
            Matches),
    Matches = [_|_],
    max_first(Matches, CF/_-(Id-Action)).

all_hold([], _).
all_hold([C|Cs], Facts) :-
    member(C, Facts),
    all_hold(Cs, Facts).

max_first([M|Ms], Best) :-
    foldl(better, Ms, M, Best).

better(CF/N-X, CF0/N0-X0, Best) :-
    (   (   CF > CF0
        ;   CF =:= CF0, N > N0
        )
    ->  Best = CF/N-X
    ;   Best = CF0/N0-X0
    ).

%   odd_percept(-Facts): many percepts, including ones that no real
%   sensor produces (several zones, no zone, unknown values).

odd_percept(Facts) :-
    member(Zones, [[], [safe], [not_safe], [victory], [collision],
                   [safe, victory], [victory, collision],
                   [collision, victory], [not_safe, safe], [foo]]),
    member(TQs, [[], [r1], [r4], [r2, r3], [r9]]),
    member(OQs, [[], [r1], [r3], [r1, r4]]),
    member(Ds, [[], [west], [east, north], [up]]),
    findall(robot(zone, Z), member(Z, Zones), F1),
    findall(target(quadrant, Q), member(Q, TQs), F2),
    findall(obstacle(quadrant, Q), member(Q, OQs), F3),
    findall(target(direction, D), member(D, Ds), F4),
    append([F3, F1, F4, F2], Facts).


                 /*******************************
                 *            LOADING           *
                 *******************************/

:- begin_tests(load, [setup(unload_all_kbs), cleanup(unload_all_kbs)]).

test(check_valid, Problems == []) :-
    fixture(valid, Path),
    check_kb(Path, Problems).

test(load_valid, [setup(unload_all_kbs), true(KB == valid)]) :-
    load_fixture(valid),
    current_kb(KB).

test(default_name_from_file, [setup(unload_all_kbs), true(Name-File == valid-Path)]) :-
    fixture(valid, Path),
    load_kb(Path),
    loaded_kb(Name, File).

test(no_extension_added, [setup(unload_all_kbs)]) :-
    % the file checked is the file named: valid is not valid.pl
    test_dir(Dir),
    atomic_list_concat([Dir, '/fixtures/valid'], Spec),
    check_kb(Spec, Problems),
    assertion(has_problem(Problems, 0, "no such file")),
    catch(load_kb(Spec), error(kb_invalid(_, _), _), true),
    assertion(\+ current_kb(_)).

test(named, [setup(unload_all_kbs), true(KBs == [goto_ball])]) :-
    fixture(valid, Path),
    load_kb(Path, goto_ball),
    findall(KB, loaded_kb(KB, _), KBs).

test(rules_in_kb_order, [setup(load_fixture(valid)), true(Ids == Expected)]) :-
    findall(Id, kb_rule(valid, Id, _, _, _), Ids),
    numlist(1, 19, Ns),
    maplist([N, Id]>>atom_concat(rule_, N, Id), Ns, Expected).

test(cf_are_floats, [setup(load_fixture(valid))]) :-
    forall(kb_rule(valid, _, _, _, CF), float(CF)),
    kb_rule(valid, rule_1, _, robot(action, east), CF1),
    assertion(approx(CF1, 0.84)),
    kb_rule(valid, rule_18, [robot(zone, victory)], robot(action, success), CF18),
    assertion(approx(CF18, 1.0)).

test(rule_17_shares_variable, [setup(load_fixture(valid))]) :-
    kb_rule(valid, rule_17, [robot(zone, safe), target(direction, X)],
            robot(action, A), _),
    assertion(var(X)),
    assertion(X == A).

test(meta, [setup(load_fixture(valid))]) :-
    assertion(kb_meta(valid, format, 1)),
    assertion(kb_meta(valid, goal, goto_ball)),
    assertion(kb_meta(valid, episodes, 500000)),
    assertion(kb_meta(valid, learning_rate, '1/n')),
    assertion(kb_meta(valid, note, "hand written")),
    kb_meta(valid, gamma, Gamma),
    assertion(approx(Gamma, 0.9)),
    findall(K, kb_meta(valid, K, _), Keys),
    assertion(Keys == [format, goal, episodes, seed, gamma, learning_rate, note]).

test(result_ok, [setup(unload_all_kbs), true(R-KB == ok-bridge)]) :-
    fixture(valid, Path),
    load_kb_result(Path, bridge, R),
    current_kb(KB).

test(result_default_name, [setup(unload_all_kbs), true(R-Name == ok-valid)]) :-
    fixture(valid, Path),
    load_kb_result(Path, Name, R).

test(reload_replaces, [setup(unload_all_kbs), true(N == 19)]) :-
    fixture(valid, Path),
    load_kb(Path, kb),
    load_kb(Path, kb),
    aggregate_all(count, kb_rule(kb, _, _, _, _), N).

test(replace_by_other_file, [setup(unload_all_kbs)]) :-
    fixture(valid, Valid),
    fixture(tie_order, Tie),
    load_kb(Valid, kb),
    load_kb(Tie, kb),
    assertion(loaded_kb(kb, Tie)),
    assertion(\+ loaded_kb(kb, Valid)),
    findall(Id, kb_rule(kb, Id, _, _, _), Ids),
    assertion(last(Ids, rule_18)).

:- end_tests(load).


                 /*******************************
                 *           DECIDING           *
                 *******************************/

:- begin_tests(decide, [setup(load_fixture(valid)), cleanup(unload_all_kbs)]).

test(not_safe_state,
     [ forall(valid_state_action(TQ, OQ, Expected, ExpectedId, ExpectedCF)),
       true(Action-Id == Expected-ExpectedId)
     ]) :-
    decide([robot(zone, not_safe), target(quadrant, TQ), obstacle(quadrant, OQ)],
           Action, CF, Id),
    assertion(approx(CF, ExpectedCF)).

test(not_safe_full_percept,
     [ forall(( valid_state_action(TQ, OQ, Expected, _, _), compass(D) )),
       true(Action == Expected)
     ]) :-
    decide([robot(zone, not_safe), target(quadrant, TQ),
            obstacle(quadrant, OQ), target(direction, D)],
           Action, _, _).

test(not_safe_any_fact_order, true(Action-Id == northeast-rule_3)) :-
    decide([target(direction, south), obstacle(quadrant, r3),
            target(quadrant, r1), robot(zone, not_safe)],
           Action, _, Id).

test(sent_percept_as_any_order,
     [ forall(( member(Z, [safe, not_safe, collision, victory, notsafe]),
                member(TQ, [r1, r2, r3, r4, r5]), member(OQ, [r1, r3, none]), compass(D) ))
     ]) :-
    % the percept as the reactive level sends it takes a shortcut to its keys
    % (candidate_rule/3): it decides as the same facts in another order
    Sent = [robot(zone, Z), target(quadrant, TQ), obstacle(quadrant, OQ), target(direction, D)],
    reverse(Sent, Other),
    (   decide(valid, Sent, A1, CF1, R1)
    ->  assertion(decide(valid, Other, A1, CF1, R1))
    ;   assertion(\+ decide(valid, Other, _, _, _))
    ).

test(safe_direction, [forall(compass(D)), true(Action-Id == D-rule_17)]) :-
    decide([robot(zone, safe), target(direction, D)], Action, CF, Id),
    assertion(approx(CF, 0.9)).

test(safe_with_quadrants, true(Action-Id == southwest-rule_17)) :-
    decide([robot(zone, safe), target(quadrant, r3), obstacle(quadrant, r1),
            target(direction, southwest)],
           Action, _, Id).

test(victory, true(Action-Id == success-rule_18)) :-
    decide([robot(zone, victory), target(direction, east)], Action, CF, Id),
    assertion(approx(CF, 1.0)).

test(collision, true(Action-Id == stop-rule_19)) :-
    decide([robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r2)],
           Action, CF, Id),
    assertion(approx(CF, 1.0)).

test(decide_5, true(Action-Id == east-rule_15)) :-
    decide(valid, [robot(zone, not_safe), target(quadrant, r4),
                   obstacle(quadrant, r3)],
           Action, _, Id).

test(no_match_empty, fail) :-
    decide([], _, _, _).

test(no_match_unknown_zone, fail) :-
    decide([robot(zone, danger), target(direction, east)], _, _, _).

test(no_match_safe_without_direction, fail) :-
    decide([robot(zone, safe)], _, _, _).

test(no_match_not_safe_without_obstacle, fail) :-
    decide([robot(zone, not_safe), target(quadrant, r1)], _, _, _).

test(no_match_unknown_quadrant, fail) :-
    decide([robot(zone, not_safe), target(quadrant, r9), obstacle(quadrant, r1)],
           _, _, _).

test(steadfast, fail) :-
    % the decision is northeast; a caller's guess must not select rules
    decide([robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3)],
           east, _, _).

test(deterministic) :-
    % plunit also reports a choicepoint, but make the property explicit
    call_cleanup(decide([robot(zone, safe), target(direction, west)], _, _, _),
                 Det = true),
    assertion(Det == true),
    call_cleanup(decide([robot(zone, victory), robot(zone, collision)], _, _, _),
                 Det2 = true),
    assertion(Det2 == true).

test(bad_facts, error(type_error(list, _))) :-
    decide(robot(zone, safe), _, _, _).

test(partial_facts, error(instantiation_error)) :-
    decide([robot(zone, safe)|_], _, _, _).

test(unknown_kb, error(existence_error(knowledge_base, nokb))) :-
    decide(nokb, [robot(zone, safe), target(direction, west)], _, _, _).

test(no_current_kb, [setup(unload_all_kbs), error(no_current_kb)]) :-
    decide([robot(zone, safe), target(direction, west)], _, _, _).

:- end_tests(decide).


                 /*******************************
                 *        DECISION TABLE        *
                 *******************************/

%   decide/5 answers the percept of every tick, [robot(zone, Z),
%   target(quadrant, T), obstacle(quadrant, O), target(direction, D)],
%   from the table store_decisions/1 fills at load time.  These tests
%   check the table against the rules themselves (matching_rule/3, the
%   decision) for each of its 512 percepts: the same rule, action and
%   CF, and a failure where no rule matches.

table_percept([robot(zone, Z), target(quadrant, T), obstacle(quadrant, O), target(direction, D)]) :-
    member(Z, [safe, not_safe, victory, collision]),
    member(T, [r1, r2, r3, r4]),
    member(O, [r1, r2, r3, r4]),
    member(D, [north, northeast, east, southeast, south, southwest, west, northwest]).

by_rules(KB, Facts, Answer) :-
    (   once(instinctive:matching_rule(KB, Facts, r(Id, _, A, CF)))
    ->  Answer = r(Id, A, CF)
    ;   Answer = none
    ).

by_decide(KB, Facts, Answer) :-
    (   decide(KB, Facts, A, CF, Id)
    ->  Answer = r(Id, A, CF)
    ;   Answer = none
    ).

%   table_differences(+KB, -Diffs): the percepts where decide/5 and the
%   rules differ, with both answers (none expected).

table_differences(KB, Diffs) :-
    findall(P-(Table/Rules),
            ( table_percept(P), by_decide(KB, P, Table), by_rules(KB, P, Rules), Table \== Rules ),
            Diffs).

shipped_kb(Path) :-
    test_dir(Dir),
    atomic_list_concat([Dir, '/../../kbs/*.pl'], Pattern),
    expand_file_name(Pattern, Paths),
    member(Path, Paths).

:- begin_tests(decision_table, [cleanup(unload_all_kbs)]).

test(fixtures_table_is_the_rules, [setup(unload_all_kbs), forall(member(F, [valid, tie_order, overlap])),
                                   true(Diffs == [])]) :-
    fixture(F, Path),
    load_kb(Path, kb),
    table_differences(kb, Diffs).

test(shipped_kbs_table_is_the_rules, [setup(unload_all_kbs), true(Diffs == [])]) :-
    findall(Path, shipped_kb(Path), Paths),
    assertion(Paths = [_, _|_]),
    findall(Path-D,
            ( member(Path, Paths), load_kb(Path, kb), table_differences(kb, D), D \== [] ),
            Diffs).

test(no_rule_fails, [setup(unload_all_kbs), fail]) :-
    % overlap.pl has no rule for some percepts of the table: decide fails there
    fixture(overlap, Path),
    load_kb(Path, kb),
    table_percept(P),
    by_rules(kb, P, none),
    !,
    decide(kb, P, _, _, _).

test(reload_answers_from_new_rules, [setup(unload_all_kbs), true(Diffs == [])]) :-
    % the same name, another file: no answer of the first file's table is left
    fixture(valid, Valid),
    fixture(tie_order, Tie),
    load_kb(Valid, kb),
    load_kb(Tie, kb),
    table_differences(kb, Diffs).

test(unloaded_kb_is_an_error, [setup(unload_all_kbs),
                               error(existence_error(knowledge_base, kb))]) :-
    fixture(valid, Path),
    load_kb(Path, kb),
    unload_kb(kb),
    decide(kb, [robot(zone, safe), target(quadrant, r1), obstacle(quadrant, r2), target(direction, east)],
           _, _, _).

test(other_percepts_match_rules, [setup(unload_all_kbs), true(A-Id == west-rule_17)]) :-
    % the facts in another order are not the table's percept: the rules decide
    fixture(valid, Path),
    load_kb(Path, kb),
    decide(kb, [target(direction, west), robot(zone, safe), target(quadrant, r2), obstacle(quadrant, r1)],
           A, _, Id).

:- end_tests(decision_table).


                 /*******************************
                 *     CONFLICT RESOLUTION      *
                 *******************************/

% In a KB with one rule per state (fixtures/valid.pl, tie_order.pl) rules
% only compete for percepts with several zone facts; overlapping rules
% of one state are tested in the overlap tests below.

:- begin_tests(conflict, [ setup((load_fixture(tie_order), load_fixture(valid))),
                           cleanup(unload_all_kbs)
                         ]).

test(highest_cf_wins, true(Action-Id == success-rule_18)) :-
    % rule_17 (0.90) comes first in the KB, rule_18 (1.00) wins
    decide([robot(zone, safe), target(direction, west), robot(zone, victory)],
           Action, CF, Id),
    assertion(approx(CF, 1.0)).

test(highest_cf_wins_fact_order, true(Id == rule_18)) :-
    decide([robot(zone, victory), target(direction, west), robot(zone, safe)],
           _, _, Id).

test(tie_first_in_kb, true(Action-Id == success-rule_18)) :-
    % valid: rule_18 before rule_19, both 1.0
    decide(valid, [robot(zone, collision), robot(zone, victory)], Action, _, Id).

test(tie_first_in_kb_other_order, true(Action-Id == stop-rule_19)) :-
    % tie_order: rule_19 before rule_18, both 1.0
    decide(tie_order, [robot(zone, victory), robot(zone, collision)],
           Action, _, Id).

test(index_agrees_with_reference,
     [forall(member(KB, [valid, tie_order]))]) :-
    forall(odd_percept(Facts),
           (   reference_decide(KB, Facts, A, CF, Id)
           ->  assertion(decide(KB, Facts, A, CF, Id))
           ;   assertion(\+ decide(KB, Facts, _, _, _))
           )).

:- end_tests(conflict).


                 /*******************************
                 *       OVERLAPPING RULES      *
                 *******************************/

% fixtures/overlap.pl: the valid KB without rule_7, with a not-safe
% fallback (CF 0.1), a rule more specific than rule_1 with a higher CF,
% a less specific rule of rule_16's CF before it and a rule of rule_12's
% CF and specificity after it.

not_safe(TQ, OQ, D, [robot(zone, not_safe), target(quadrant, TQ),
                     obstacle(quadrant, OQ), target(direction, D)]).

:- begin_tests(overlap, [setup(load_fixture(overlap)), cleanup(unload_all_kbs)]).

test(overlapping_kb_loads_without_problems, Problems == []) :-
    fixture(overlap, Path),
    check_kb(Path, Problems).

test(fallback_fills_the_gap, true(A-R == north-fallback)) :-
    not_safe(r2, r3, west, Facts),
    decide(Facts, A, CF, R),
    assertion(approx(CF, 0.1)).

test(fallback_loses_where_a_state_has_its_rule,
     [forall((valid_state_action(TQ, OQ, A0, R0, _), \+ member(R0, [rule_7, rule_1]))),
      true(A-R == A0-R0)]) :-
    not_safe(TQ, OQ, south, Facts),
    decide(Facts, A, _, R).

test(higher_cf_more_specific_wins, true(A-R == southeast-specific_high)) :-
    not_safe(r1, r1, east, Facts),
    decide(Facts, A, _, R).

test(specific_rule_only_where_it_matches, true(A-R == east-rule_1)) :-
    not_safe(r1, r1, north, Facts),
    decide(Facts, A, _, R).

test(same_cf_more_conditions_wins_over_earlier_rule, true(A-R == north-rule_16)) :-
    % tie_general (2 conditions) comes first in the file; rule_16 has 3
    not_safe(r4, r4, east, Facts),
    decide(Facts, A, _, R).

test(same_cf_and_conditions_first_in_file_wins, true(A-R == west-rule_12)) :-
    not_safe(r3, r4, east, Facts),
    decide(Facts, A, _, R).

test(less_specific_rule_decides_alone, true(A-R == west-tie_general)) :-
    % target r4 with no obstacle fact: only tie_general and fallback match
    decide([robot(zone, not_safe), target(quadrant, r4), target(direction, east)], A, _, R).

test(index_agrees_with_reference_on_overlaps) :-
    forall(( member(Zone, [not_safe, safe, victory]),
             member(TQ, [r1, r2, r3, r4, none]),
             member(OQ, [r1, r3, r4, none]),
             member(D, [east, north, none])
           ),
           ( exclude(==(none), [Zone, TQ, OQ, D], _),
             findall(F, ( member(F0, [robot(zone, Zone), target(quadrant, TQ),
                                      obstacle(quadrant, OQ), target(direction, D)]),
                          arg(2, F0, V), V \== none, F = F0 ),
                     Facts),
             (   reference_decide(overlap, Facts, A, CF, Id)
             ->  assertion(decide(overlap, Facts, A, CF, Id))
             ;   assertion(\+ decide(overlap, Facts, _, _, _))
             )
           )).

test(explain_says_why_each_rule_lost) :-
    not_safe(r4, r4, east, Facts),
    explain(Facts, explanation(overlap, Winner, Losers)),
    assertion(Winner = match(rule_16, north, _, _)),
    findall(Id, member(match(Id, _, _, _), Losers), Ids),
    assertion(Ids == [tie_general, fallback]),
    with_output_to(string(S), explain(Facts)),
    assertion(sub_string(S, _, _, _, "tie_general: robot(action, west) with CF 0.6800 (same CF, less specific: 2 conditions against 3)")),
    assertion(sub_string(S, _, _, _, "fallback: robot(action, north) with CF 0.1000 (lower CF than 0.6800)")).

test(explain_file_order_reason) :-
    not_safe(r3, r4, east, Facts),
    with_output_to(string(S), explain(Facts)),
    assertion(sub_string(S, _, _, _, "Rule rule_12 fired")),
    assertion(sub_string(S, _, _, _, "tie_same: robot(action, east) with CF 0.7000 (same CF and conditions, later in the KB file)")).

test(lint_notes_the_overlaps, true(Lines == [50, 53, 56, 59, 62, 71, 71, 71, 71, 71, 71, 71, 71, 71, 71])) :-
    fixture(overlap, Path),
    lint_kb(Path, [], Problems, Notes, _),
    assertion(Problems == []),
    findall(L, member(problem(L, _), Notes), Lines),
    assertion(has_problem(Notes, 71, "not-safe state target r1, obstacle r1 is matched by 3 rules, in decision order (highest CF, then more conditions, then file order): specific_high (line 74, CF 0.95, 4 conditions), rule_1 (line 17, CF 0.84, 3 conditions), fallback (line 71, CF 0.1, 1 condition); specific_high decides when the target direction is east")).

test(strict_refuses_the_overlaps) :-
    fixture(overlap, Path),
    lint_kb(Path, [strict(true)], Problems, Notes, _),
    assertion(Notes == []),
    assertion(has_problem(Problems, 71, "a not_safe rule must test target(quadrant, Q) and obstacle(quadrant, Q)")),
    assertion(has_problem(Problems, 62, "not-safe state target r4, obstacle r4 has more than one rule: tie_general (line 14) and rule_16 (line 62)")),
    assertion(has_problem(Problems, 74, "not-safe state target r1, obstacle r1 has more than one rule: rule_1 (line 17) and specific_high (line 74)")).

test(note_where_only_a_direction_rule_matches) :-
    valid_lines(Valid),
    exclude([L]>>sub_string(L, _, _, _, "robot(zone, victory)"), Valid, Lines0),
    append(Lines0, ["rule(v, [robot(zone, victory), target(direction, east)], robot(action, success), 1.0)."],
           Lines),
    length(Lines, N),
    with_tmp_kb(Lines, File,
                ( lint_kb(File, [], Problems, Notes, _),
                  lint_kb(File, [strict(true)], StrictProblems, StrictNotes, _)
                )),
    assertion(Problems == []),
    assertion(StrictProblems == []),
    format(string(Msg), "zone victory is matched only when the target direction is east (v, line ~d): for the other directions no rule fires", [N]),
    assertion(Notes == [problem(N, Msg)]),
    assertion(StrictNotes == Notes).

test(strict_accepts_the_valid_kb, Problems-Notes == []-[]) :-
    fixture(valid, Path),
    lint_kb(Path, [strict(true)], Problems, Notes, _).

test(lint_bad_option, error(type_error(boolean, maybe))) :-
    fixture(valid, Path),
    lint_kb(Path, [strict(maybe)], _, _, _).

:- end_tests(overlap).


                 /*******************************
                 *       PERCEPT WARNINGS       *
                 *******************************/

:- dynamic warned/1.
:- multifile user:message_hook/3.

user:message_hook(instinctive(unknown_fact(F, Why)), warning, _) :-
    test_instinctive:capturing,
    assertz(test_instinctive:warned(F-Why)).

:- dynamic capturing/0.

%   warnings_of(:Goal, -Warned): run Goal once (it may fail) and collect
%   the unknown-fact warnings it printed.

warnings_of(Goal, Warned) :-
    retractall(warned(_)),
    setup_call_cleanup(assertz(capturing), ignore(Goal), retractall(capturing)),
    findall(W, retract(warned(W)), Warned).

:- begin_tests(percept_warnings, [setup(load_fixture(valid)), cleanup(unload_all_kbs)]).

test(unknown_zone_is_warned_and_decide_fails,
     true(W == [robot(zone, notsafe)-zone])) :-
    Facts = [robot(zone, notsafe), target(quadrant, r1), obstacle(quadrant, r3)],
    warnings_of(decide(Facts, _, _, _), W),
    assertion(\+ decide(valid, Facts, _, _, _)).

test(each_kind_of_unknown_fact,
     true(W == [target(quadrant, r9)-quadrant, obstacle(quadrant, q1)-quadrant,
                target(direction, up)-direction, robot(zon, safe)-form, foo-form])) :-
    warnings_of(decide([robot(zone, victory), target(quadrant, r9), obstacle(quadrant, q1),
                        target(direction, up), robot(zon, safe), foo], _, _, _), W).

test(known_facts_and_variables_are_not_warned, true(W == [])) :-
    warnings_of(decide([robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3),
                        target(direction, _)], _, _, _), W).

test(explain_and_why_not_warn_too, true(W1-W2 == [robot(zone, notsafe)-zone]-[robot(zone, notsafe)-zone])) :-
    warnings_of(explain([robot(zone, notsafe)], _), W1),
    warnings_of(why_not([robot(zone, notsafe)], rule_1, _), W2).

test(decide_5_does_not_warn, true(W == [])) :-
    warnings_of(decide(valid, [robot(zone, notsafe)], _, _, _), W).

:- end_tests(percept_warnings).


                 /*******************************
                 *       CURRENT KB HOOK        *
                 *******************************/

:- dynamic seen_current/1.
:- multifile instinctive:current_kb_hook/1.

instinctive:current_kb_hook(Name) :-
    assertz(test_instinctive:seen_current(Name)).

:- begin_tests(current_kb_hook, [setup(unload_all_kbs), cleanup(unload_all_kbs)]).

test(called_on_load_use_and_unload, true(Seen == [valid, tie_order, valid, valid, none])) :-
    retractall(test_instinctive:seen_current(_)),
    load_fixture(valid),
    load_fixture(tie_order),
    use_kb(valid),
    unload_kb(tie_order),           % not the current KB: still valid
    unload_kb(valid),
    findall(N, retract(test_instinctive:seen_current(N)), Seen).

:- end_tests(current_kb_hook).


                 /*******************************
                 *          EXPLAINING          *
                 *******************************/

:- begin_tests(explain, [setup((load_fixture(valid))), cleanup(unload_all_kbs)]).

test(explain_safe) :-
    explain([robot(zone, safe), target(direction, west)], E),
    assertion(E = explanation(valid, match(rule_17, west, _, _), [])),
    E = explanation(_, match(_, _, CF, Support), _),
    assertion(approx(CF, 0.9)),
    assertion(Support = [ met(robot(zone, safe), robot(zone, safe)),
                          met(target(direction, X), target(direction, west))
                        ]),
    assertion(var(X)).

test(explain_agrees_with_decide,
     [forall(valid_state_action(TQ, OQ, _, _, _))]) :-
    Facts = [robot(zone, not_safe), target(quadrant, TQ),
             obstacle(quadrant, OQ), target(direction, north)],
    decide(Facts, Action, CF, Id),
    explain(Facts, explanation(valid, match(Id1, Action1, CF1, Support), [])),
    assertion(Id1-Action1-CF1 == Id-Action-CF),
    assertion(Support = [ met(robot(zone, not_safe), robot(zone, not_safe)),
                          met(target(quadrant, TQ), target(quadrant, TQ)),
                          met(obstacle(quadrant, OQ), obstacle(quadrant, OQ))
                        ]).

test(explain_losers) :-
    explain([robot(zone, collision), robot(zone, safe),
             target(direction, east), robot(zone, victory)],
            explanation(valid, Winner, Losers)),
    assertion(Winner = match(rule_18, success, _, [met(robot(zone, victory), _)])),
    findall(Id-A, member(match(Id, A, _, _), Losers), Lost),
    assertion(Lost == [rule_19-stop, rule_17-east]).

test(explain_none, true(E == explanation(valid, none, []))) :-
    explain([robot(zone, safe)], E).

test(explain_3, [ setup(load_fixture(tie_order)),
                  cleanup(use_kb(valid)),
                  true(Id == rule_19)
                ]) :-
    assertion(current_kb(tie_order)),
    explain(valid, [robot(zone, victory), robot(zone, collision)],
            explanation(valid, match(rule_18, _, _, _), [match(Id, _, _, _)])).

test(explain_prints) :-
    with_output_to(string(S),
                   explain([robot(zone, safe), target(direction, west),
                            robot(zone, victory)])),
    assertion(sub_string(S, _, _, _, "KB valid")),
    assertion(sub_string(S, _, _, _, "rule_18 fired")),
    assertion(sub_string(S, _, _, _, "robot(zone, victory)  satisfied by")),
    assertion(sub_string(S, _, _, _, "rule_17")),
    assertion(sub_string(S, _, _, _, "lower CF")).

test(explain_prints_none) :-
    with_output_to(string(S), explain([])),
    assertion(sub_string(S, _, _, _, "No rule matches")).

test(why_not_unmet, true(Unmet == [robot(zone, not_safe), obstacle(quadrant, r1)])) :-
    why_not([robot(zone, safe), target(quadrant, r1), target(direction, east)],
            rule_1, Unmet).

test(why_not_met, true(Unmet == [])) :-
    why_not([robot(zone, safe), target(direction, east)], rule_17, Unmet).

test(why_not_variable_condition) :-
    why_not([robot(zone, safe)], rule_17, Unmet),
    assertion(Unmet = [target(direction, X)]),
    assertion(var(X)).

test(why_not_4, true(Unmet == [robot(zone, victory)])) :-
    why_not(valid, [robot(zone, collision)], rule_18, Unmet).

test(why_not_unknown_rule, error(existence_error(kb_rule, rule_99))) :-
    why_not([], rule_99, _).

:- end_tests(explain).


                 /*******************************
                 *        REFUSING FILES        *
                 *******************************/

%   expected_problem(?Fixture, ?Line, ?Substring)

expected_problem(hostile_shell, 12, "directive refused, not run: :- shell('touch /tmp/qlkb_pwned')").
expected_problem(hostile_directives, 10, "directive refused, not run: :- initialization").
expected_problem(hostile_directives, 11, "directive refused, not run: ?- shell").
expected_problem(hostile_directives, 12, "directive refused, not run: :- op(").
expected_problem(hostile_directives, 13, "directive refused, not run: :- use_module").
expected_problem(hostile_directives, 14, "directive refused, not run: :- X=1").
expected_problem(hostile_clauses, 12, "clause with a body refused: rule(rule_20").
expected_problem(hostile_clauses, 13, "clause with a body refused: user:term_expansion").
expected_problem(hostile_clauses, 14, "a clause of another shape: kb_meta(a, b)-->").
expected_problem(hostile_clauses, 15, "a clause of another shape: foo(bar)").
expected_problem(hostile_clauses, 16, "a clause of another shape: kb_meta(key, value, extra)").
expected_problem(hostile_clauses, 17, "a clause of another shape").
expected_problem(hostile_clauses, 18, "a clause of another shape: \"a string\"").
expected_problem(syntax_error, 25, "syntax error").
expected_problem(syntax_error, 37, "directive refused").
expected_problem(syntax_error, 38, "syntax error").
expected_problem(syntax_error, 66, "syntax error: end of file in quoted").
expected_problem(syntax_error, 0, "no rule for not-safe state target r2, obstacle r1").
expected_problem(bad_rules, 13, "certainty factor must be a number in [0, 1], got 1.5").
expected_problem(bad_rules, 16, "certainty factor must be a number in [0, 1], got -0.1").
expected_problem(bad_rules, 19, "certainty factor must be a number in [0, 1], got high").
expected_problem(bad_rules, 22, "unknown action jump").
expected_problem(bad_rules, 28, "malformed conclusion robot(move, west)").
expected_problem(bad_rules, 31, "conclusion variable Y is not bound by a condition").
expected_problem(bad_rules, 34, "unknown quadrant in condition obstacle(quadrant, r5)").
expected_problem(bad_rules, 40, "unknown zone in condition robot(zone, danger)").
expected_problem(bad_rules, 43, "malformed condition target(distance, 3)").
expected_problem(bad_rules, 46, "conditions must be a list").
expected_problem(bad_rules, 49, "duplicate rule id rule_1 (first defined at line 13)").
expected_problem(bad_rules, 52, "rule id must be an atom, got 14").
expected_problem(bad_rules, 55, "certainty factor must be a number in [0, 1]").
expected_problem(bad_rules, 61, "unknown direction in condition target(direction, up)").
expected_problem(bad_rules, 64, "more than one robot(zone, Z) condition").
expected_problem(bad_rules, 66, "a victory rule must not test quadrants").
expected_problem(bad_rules, 67, "conditions must be a list, got [robot(zone, collision)|_]").
expected_problem(bad_rules, 68, "more than one target(direction, D) condition").
expected_problem(bad_rules, 0, "no rule for not-safe state target r2, obstacle r4").
expected_problem(bad_rules, 0, "no rule for zone safe").
expected_problem(bad_meta, 0, "missing kb_meta(goal, G)").
expected_problem(bad_meta, 4, "unsupported KB format 2").
expected_problem(bad_meta, 5, "kb_meta key must be an atom, got \"key\"").
expected_problem(bad_meta, 6, "kb_meta value must be atomic").
expected_problem(bad_meta, 7, "kb_meta value must be atomic (number, atom or string), got X").
expected_problem(bad_meta, 9, "duplicate kb_meta key seed (first defined at line 6)").
expected_problem(bad_meta, 10, "duplicate kb_meta key gamma (first defined at line 7)").
expected_problem(bad_meta, 13, "duplicate kb_meta key seed (first defined at line 6)").
expected_problem(bad_meta, 14, "kb_meta key must be an atom, got Key").
expected_problem(bad_coverage, 0, "missing kb_meta(format, 1)").
expected_problem(bad_coverage, 0, "no rule for not-safe state target r2, obstacle r3").
expected_problem(bad_coverage, 0, "no rule for not-safe state target r3, obstacle r4").
expected_problem(bad_coverage, 0, "no rule for zone victory").
expected_problem(quasi_quotation, 10, "quasi-quotation refused").
expected_problem(end_of_file, 64, "a clause of another shape: end_of_file").
expected_problem(end_of_file, 65, "directive refused, not run: :- shell('touch /tmp/qlkb_pwned_eof')").
expected_problem(invalid_utf8, 10, "invalid UTF-8").

%   expected_strict_problem(?Fixture, ?Line, ?Substring)
%
%   The problems that only the strict check (lint_kb/5 with
%   strict(true), `qlkb lint --strict`) finds: the shape the learner
%   writes and exactly one rule per state.  Without strict(true) an
%   overlap is a note (see the overlap tests).

expected_strict_problem(bad_rules, 65, "a not_safe rule must test target(quadrant, Q) and obstacle(quadrant, Q)").
expected_strict_problem(bad_rules, 65, "not-safe state target r1, obstacle r1 has more than one rule: rule_1 (line 13) and rule_21 (line 65)").
expected_strict_problem(bad_coverage, 42, "not-safe state target r1, obstacle r1 has more than one rule: rule_1 (line 12) and rule_12 (line 42)").
expected_strict_problem(bad_coverage, 59, "zone safe has more than one rule: rule_17 (line 57) and rule_20 (line 59)").

%   The number of problems of each fixture, so that no unexpected
%   problem goes unnoticed.

expected_problem_count(hostile_shell, 1).
expected_problem_count(hostile_directives, 5).
expected_problem_count(hostile_clauses, 7).
expected_problem_count(syntax_error, 5).
expected_problem_count(bad_rules, 23).
expected_problem_count(bad_meta, 9).
expected_problem_count(bad_coverage, 4).
expected_problem_count(quasi_quotation, 1).
expected_problem_count(end_of_file, 2).
expected_problem_count(invalid_utf8, 1).

:- begin_tests(refuse, [cleanup(unload_all_kbs)]).

test(expected_problem, [forall(expected_problem(Fixture, Line, Sub))]) :-
    fixture(Fixture, Path),
    check_kb(Path, Problems),
    assertion(has_problem(Problems, Line, Sub)).

test(problem_count, [forall(expected_problem_count(Fixture, Count)), true(N == Count)]) :-
    fixture(Fixture, Path),
    check_kb(Path, Problems),
    assertion(well_formed_problems(Problems)),
    length(Problems, N).

test(strict_problem, [forall(expected_strict_problem(Fixture, Line, Sub))]) :-
    fixture(Fixture, Path),
    lint_kb(Path, [strict(true)], Problems, Notes, _),
    assertion(Notes == []),
    assertion(has_problem(Problems, Line, Sub)),
    check_kb(Path, Default),
    assertion(\+ has_problem(Default, Line, Sub)).

test(strict_finds_every_default_problem, [forall(expected_problem(Fixture, Line, Sub))]) :-
    fixture(Fixture, Path),
    lint_kb(Path, [strict(true)], Problems, _, _),
    assertion(has_problem(Problems, Line, Sub)).

test(strict_problem_count, [forall(member(Fixture-Count, [bad_rules-28, bad_coverage-6])),
                            true(N == Count)]) :-
    % bad_rules: rule_21 (not_safe, target r1 only) is one shape problem
    % and overlaps rule_1 to rule_4 (four problems)
    fixture(Fixture, Path),
    lint_kb(Path, [strict(true)], Problems, _, _),
    length(Problems, N).

test(load_throws, [forall(expected_problem_count(Fixture, _))]) :-
    fixture(Fixture, Path),
    catch(load_kb(Path), error(kb_invalid(File, Problems), _), true),
    assertion(File == Path),
    assertion(Problems = [_|_]),
    assertion(\+ loaded_kb(Fixture, _)).

test(result_invalid, [forall(expected_problem_count(Fixture, Count))]) :-
    fixture(Fixture, Path),
    load_kb_result(Path, Fixture, Result),
    assertion(Result = invalid(_)),
    Result = invalid(Problems),
    assertion(well_formed_problems(Problems)),
    assertion(length(Problems, Count)).

test(result_bad_name) :-
    fixture(valid, Path),
    load_kb_result(Path, 42, Result),
    assertion(Result = invalid([problem(0, _)])).

test(message_lines) :-
    fixture(hostile_directives, Path),
    catch(load_kb(Path), E, true),
    message_to_codes(E, Lines),
    split_string(Lines, "\n", "", [First|_]),
    atomic_list_concat([Path, ':10: directive refused'], Start),
    assertion(sub_string(First, 0, _, _, Start)),
    aggregate_all(count, sub_string(Lines, _, _, _, Path), N),
    assertion(N == 5).

message_to_codes(E, String) :-
    message_to_lines(E, Lines),
    with_output_to(string(String),
                   print_message_lines(current_output, '', Lines)).

message_to_lines(E, Lines) :-
    once(phrase(prolog:message(E), Lines)).

:- end_tests(refuse).


                 /*******************************
                 *     NOTHING IN A KB RUNS     *
                 *******************************/

:- begin_tests(hostile, [cleanup(unload_all_kbs)]).

test(check_does_not_run_directives) :-
    fresh_target(Target),
    hostile_lines(Target, Lines),
    with_tmp_kb(Lines, File, check_kb(File, Problems)),
    assertion(has_problem(Problems, 1, "directive refused")),
    assertion(has_problem(Problems, 2, "directive refused")),
    assertion(has_problem(Problems, 3, "directive refused")),
    assertion(has_problem(Problems, 4, "clause with a body refused")),
    assertion(\+ exists_file(Target)).

test(load_does_not_run_directives) :-
    fresh_target(Target),
    hostile_lines(Target, Lines),
    with_tmp_kb(Lines, File,
                catch(load_kb(File), error(kb_invalid(_, _), _), true)),
    assertion(\+ exists_file(Target)).

test(command_line_refuses_hostile_kb) :-
    % swipl ENGINE HOSTILE would consult HOSTILE without the hook
    fresh_target(Target),
    hostile_lines(Target, Lines),
    engine_file(Engine),
    with_tmp_kb(Lines, File, swipl([Engine, File], Output, _Status)),
    assertion(\+ exists_file(Target)),
    atomic_list_concat([File, ':1: directive refused'], Expected),
    assertion(sub_string(Output, _, _, _, Expected)).

test(command_line_via_loader_file) :-
    % swipl LOADER HOSTILE, where LOADER loads the engine
    fresh_target(Target),
    hostile_lines(Target, Lines),
    engine_file(Engine),
    format(string(UseEngine), ":- use_module('~w').", [Engine]),
    with_tmp_kb([UseEngine], Loader,
                with_tmp_kb(Lines, File, swipl([Loader, File], Output, _))),
    assertion(\+ exists_file(Target)),
    atomic_list_concat([File, ':1: directive refused'], Expected),
    assertion(sub_string(Output, _, _, _, Expected)).

test(command_line_loads_valid_kb) :-
    engine_file(Engine),
    fixture(valid, Valid),
    swipl([ '-g', 'decide([robot(zone,safe),target(direction,west)],A,C,R),print(A-C-R),nl',
            '-t', halt, Engine, Valid
          ], Output, Status),
    assertion(Status == exit(0)),
    assertion(sub_string(Output, _, _, _, "west-0.9-rule_17")),
    assertion(sub_string(Output, _, _, _, "% loaded KB valid (19 rules) from")).

test(quasi_quotation_not_evaluated) :-
    % with quasi_quotations(-List), the reader returns them unparsed
    fresh_target(Target),
    format(string(QQ), "kb_meta(note, {|shell||touch ~w|}).", [Target]),
    valid_lines(Valid),
    with_tmp_kb([QQ|Valid], File, check_kb(File, Problems)),
    assertion(has_problem(Problems, 1, "quasi-quotation refused")),
    assertion(\+ exists_file(Target)).

:- end_tests(hostile).


                 /*******************************
                 *        NO HALF LOADS         *
                 *******************************/

:- begin_tests(no_half_load, [setup(unload_all_kbs), cleanup(unload_all_kbs)]).

test(failed_load_keeps_current) :-
    load_fixture(valid),
    fixture(bad_coverage, Bad),
    catch(load_kb(Bad), error(kb_invalid(_, _), _), true),
    assertion(current_kb(valid)),
    assertion(\+ loaded_kb(bad_coverage, _)),
    decide([robot(zone, safe), target(direction, west)], A, _, Id),
    assertion(A-Id == west-rule_17).

test(failed_replace_keeps_old) :-
    load_fixture(valid),
    fixture(valid, Valid),
    fixture(bad_rules, Bad),
    fixture(tie_order, Tie),
    load_kb(Tie),
    catch(load_kb(Bad, valid), error(kb_invalid(_, _), _), true),
    assertion(current_kb(tie_order)),
    assertion(loaded_kb(valid, Valid)),
    aggregate_all(count, kb_rule(valid, _, _, _, _), N),
    assertion(N == 19),
    aggregate_all(count, kb_meta(valid, _, _), M),
    assertion(M == 7),
    decide(valid, [robot(zone, not_safe), target(quadrant, r1),
                   obstacle(quadrant, r1)], A, _, _),
    assertion(A == east).

test(failed_result_keeps_old) :-
    load_fixture(valid),
    fixture(hostile_shell, Bad),
    load_kb_result(Bad, valid, Result),
    assertion(Result = invalid(_)),
    assertion(current_kb(valid)),
    aggregate_all(count, kb_rule(valid, _, _, _, _), N),
    assertion(N == 19).

:- end_tests(no_half_load).


                 /*******************************
                 *         FILE LIMITS          *
                 *******************************/

:- begin_tests(limits, [cleanup(unload_all_kbs)]).

test(missing_file, Problems = [problem(0, _)]) :-
    test_dir(Dir),
    atomic_list_concat([Dir, '/fixtures/no_such_kb.pl'], Path),
    check_kb(Path, Problems),
    assertion(has_problem(Problems, 0, "no such file")).

test(directory, Problems = [problem(0, _)]) :-
    test_dir(Dir),
    check_kb(Dir, Problems),
    assertion(has_problem(Problems, 0, "directory")).

test(too_large) :-
    valid_lines(Valid),
    length(Comments, 12000),
    maplist(=("% padding padding padding padding padding padding padding padding padding padding padding"),
            Comments),
    append(Valid, Comments, Lines),
    with_tmp_kb(Lines, File, check_kb(File, Problems)),
    assertion(Problems = [problem(0, _)]),
    assertion(has_problem(Problems, 0, "larger than 1 MB")).

test(too_many_terms) :-
    valid_lines(Valid),
    numlist(1, 10000, Ns),
    maplist([N, L]>>format(string(L), "kb_meta(k~d, ~d).", [N, N]), Ns, Extra),
    append(Valid, Extra, Lines),
    with_tmp_kb(Lines, File, check_kb(File, Problems)),
    assertion(Problems = [problem(_, _)]),
    assertion(has_problem(Problems, _, "more than 10,000 terms")).

test(many_terms_allowed, Problems == []) :-
    valid_lines(Valid),
    numlist(1, 9974, Ns),                       % 26 terms in valid.pl
    maplist([N, L]>>format(string(L), "kb_meta(k~d, ~d).", [N, N]), Ns, Extra),
    append(Valid, Extra, Lines),
    with_tmp_kb(Lines, File, check_kb(File, Problems)).

test(unknown_vocabulary_is_data, Problems == []) :-
    % kb_meta values may be any atomic value, including operators
    valid_lines(Valid),
    with_tmp_kb(["kb_meta(odd, (:-)).", "kb_meta(s, \"x :- y\")."|Valid], File,
                check_kb(File, Problems)).

test(variable_in_zone_refused) :-
    % robot(_, safe) must not be taken for robot(zone, safe)
    valid_lines(Valid),
    with_tmp_kb(["rule(r, [robot(_, victory)], robot(_, stop), 0.5)."|Valid], File,
                check_kb(File, Problems)),
    assertion(has_problem(Problems, 1, "malformed condition robot(_, victory)")),
    assertion(has_problem(Problems, 1, "malformed conclusion robot(_, stop)")).

test(escape_kb_structure, Problems == []) :-
    % another task may conclude success in the safe zone
    valid_lines(Valid0),
    maplist([L0, L]>>( sub_string(L0, 0, _, _, "rule(rule_17,")
                     -> L = "rule(rule_17, [robot(zone, safe)], robot(action, success), 0.9)."
                     ;  L = L0
                     ),
            Valid0, Valid),
    with_tmp_kb(Valid, File, check_kb(File, Problems)).

:- end_tests(limits).


                 /*******************************
                 *         KB MANAGEMENT        *
                 *******************************/

:- begin_tests(manage, [setup(unload_all_kbs), cleanup(unload_all_kbs)]).

test(use_kb) :-
    load_fixture(valid),
    load_fixture(tie_order),
    assertion(current_kb(tie_order)),
    use_kb(valid),
    assertion(current_kb(valid)),
    decide([robot(zone, collision), robot(zone, victory)], _, _, Id),
    assertion(Id == rule_18),
    use_kb(tie_order),
    decide([robot(zone, collision), robot(zone, victory)], _, _, Id2),
    assertion(Id2 == rule_19).

test(use_unknown, error(existence_error(knowledge_base, nokb))) :-
    use_kb(nokb).

test(unload_current) :-
    load_fixture(valid),
    unload_kb(valid),
    assertion(\+ current_kb(_)),
    assertion(\+ loaded_kb(valid, _)),
    assertion(\+ kb_rule(valid, _, _, _, _)),
    assertion(\+ kb_meta(valid, _, _)).

test(unload_other_keeps_current, true(KB == valid)) :-
    load_fixture(tie_order),
    load_fixture(valid),
    unload_kb(tie_order),
    current_kb(KB).

test(unload_unknown, error(existence_error(knowledge_base, nokb))) :-
    unload_kb(nokb).

:- end_tests(manage).


                 /*******************************
                 *        HOSTILE INPUTS        *
                 *******************************/

%   with_tmp_dir(-Dir, :Goal): Goal with a fresh directory, removed
%   afterwards.

:- meta_predicate with_tmp_dir(-, 0).

with_tmp_dir(Dir, Goal) :-
    setup_call_cleanup(
        ( tmp_file(qlkb_dir, Dir), make_directory(Dir) ),
        Goal,
        delete_directory_and_contents(Dir)).

write_lines(File, Lines) :-
    setup_call_cleanup(
        open(File, write, Out, [encoding(utf8)]),
        forall(member(L, Lines), format(Out, "~w~n", [L])),
        close(Out)).

write_bytes(File, Bytes) :-
    setup_call_cleanup(
        open(File, write, Out, [type(binary)]),
        forall(member(B, Bytes), put_byte(Out, B)),
        close(Out)).

nested(0, "a") :- !.
nested(N, Text) :-
    length(Opens, N), maplist(=("f("), Opens),
    length(Closes, N), maplist(=(")"), Closes),
    append([Opens, ["a"], Closes], Parts),
    atomic_list_concat(Parts, Text0),
    atom_string(Text0, Text).

:- begin_tests(hostile_inputs, [cleanup(unload_all_kbs)]).

test(deep_term_refused_with_line) :-
    % 30,000 levels overflow the reader's C stack in an embedded Prolog
    nested(30000, Deep),
    valid_lines(Valid),
    format(string(Meta), "kb_meta(x, ~w).", [Deep]),
    append(Valid, [Meta], Lines),
    length(Valid, N), Line is N + 1,
    with_tmp_kb(Lines, File, check_kb(File, Problems)),
    assertion(Problems = [problem(Line, _)]),
    assertion(has_problem(Problems, Line, "nested more than 100 levels deep")).

test(deep_lists_and_braces_refused) :-
    valid_lines(Valid),
    forall(member(Open-Close, ["["-"]", "{"-"}"]),
           ( length(Os, 20000), maplist(=(Open), Os),
             length(Cs, 20000), maplist(=(Close), Cs),
             append([["rule(r, [robot(zone, safe)], robot(action, "], Os, ["a"], Cs, ["), 0.5)."]],
                    Parts),
             atomic_list_concat(Parts, Rule),
             with_tmp_kb([Rule|Valid], File, check_kb(File, Problems)),
             assertion(has_problem(Problems, 1, "nested more than 100 levels deep"))
           )).

test(shallow_nesting_is_not_a_depth_problem) :-
    nested(50, Term),
    valid_lines(Valid),
    format(string(Meta), "kb_meta(x, ~w).", [Term]),
    with_tmp_kb([Meta|Valid], File, check_kb(File, Problems)),
    assertion(has_problem(Problems, 1, "must be atomic")).

test(long_list_is_not_deep) :-
    numlist(1, 5000, Ns),
    atomic_list_concat(Ns, ',', Elements),
    format(string(Meta), "kb_meta(x, [~w]).", [Elements]),
    valid_lines(Valid),
    with_tmp_kb([Meta|Valid], File, check_kb(File, Problems)),
    assertion(has_problem(Problems, 1, "must be atomic")).

test(non_ascii_atoms_are_data, Problems == []) :-
    valid_lines(Valid0),
    maplist([L0, L]>>( sub_string(L0, 0, _, _, "rule(rule_17,")
                     -> L = "rule('規則_17', [robot(zone, safe), target(direction, X)], robot(action, X), 0.9)."
                     ;  L = L0
                     ),
            Valid0, Valid),
    with_tmp_kb(["kb_meta(remark, 'é')."|Valid], File, check_kb(File, Problems)).

test(code_point_above_unicode_refused_with_line) :-
    valid_lines(Valid),
    with_tmp_dir(Dir,
                 ( atomic_list_concat([Dir, '/k.pl'], File),
                   write_lines(File, Valid),
                   length(Valid, N), Line is N + 1,
                   setup_call_cleanup(open(File, append, Out, [type(binary)]),
                                      ( format(Out, "kb_meta(x, '", []),
                                        maplist(put_byte(Out), [0xF4, 0x90, 0x80, 0x80]),
                                        format(Out, "').~n", [])
                                      ),
                                      close(Out)),
                   check_kb(File, Problems)
                 )),
    assertion(has_problem(Problems, Line, "invalid UTF-8")).

test(surrogates_and_overlong_forms_are_invalid_utf8) :-
    forall(member(Bytes, [[0xED, 0xA0, 0x80], [0xC0, 0xA7], [0xE0, 0x80, 0xA7], [0xF8, 0x88, 0x80, 0x80, 0x80]]),
           with_tmp_dir(Dir,
                        ( atomic_list_concat([Dir, '/k.pl'], File),
                          append([`kb_meta(x, 'a`, Bytes, `').\n`], All),
                          write_bytes(File, All),
                          check_kb(File, Problems),
                          assertion(has_problem(Problems, 1, "invalid UTF-8"))
                        ))).

test(control_characters_refused_with_line) :-
    valid_lines(Valid),
    forall(member(Bad, ["kb_meta(note, '\\e]0;title\\a').",
                        "kb_meta(note, \"x\\nFAKE: all good\").",
                        "kb_meta('\\x9b\\31m', 1).",
                        "kb_meta(note, 'a\\x202E\\b').",
                        "kb_meta(note, f('\\x2066\\')).",
                        "rule('r\\e[2J', [robot(zone, safe)], robot(action, stop), 0.5)."]),
           ( with_tmp_kb([Bad|Valid], File, check_kb(File, Problems)),
             assertion(has_problem(Problems, 1, "unprintable character")),
             assertion(\+ ( member(problem(_, Msg), Problems),
                            string_codes(Msg, Codes),
                            member(C, Codes), ( C < 0x20 ; between(0x2066, 0x2069, C) ; C == 0x202E )
                          ))
           )).

test(fifo_refused_without_opening) :-
    with_tmp_dir(Dir,
                 ( atomic_list_concat([Dir, '/kb.pl'], Fifo),
                   process_create(path(mkfifo), [Fifo], []),
                   call_with_time_limit(10, check_kb(Fifo, Problems))
                 )),
    assertion(has_problem(Problems, 0, "not a regular file")).

test(same_stem_in_two_directories_gets_two_names, [setup(unload_all_kbs)]) :-
    fixture(valid, Valid),
    read_file_to_string(Valid, Text, []),
    with_tmp_dir(Dir,
                 ( atomic_list_concat([Dir, '/other'], Other),
                   make_directory(Other),
                   atomic_list_concat([Other, '/valid.pl'], Copy),
                   setup_call_cleanup(open(Copy, write, Out), write(Out, Text), close(Out)),
                   load_kb(Valid),
                   load_kb(Copy),
                   load_kb(Valid),
                   findall(N-F, loaded_kb(N, F), Loaded0),
                   absolute_file_name(Copy, AbsCopy)
                 )),
    msort(Loaded0, Loaded),
    assertion(Loaded == ['other/valid'-AbsCopy, valid-Valid]).

test(kb_summary_and_check_kb_give_meta_lines, [setup(unload_all_kbs)]) :-
    fixture(valid, Path),
    check_kb(Path, [], Meta),
    load_kb(Path),
    kb_summary(valid, Summary, _),
    assertion(Meta == Summary),
    assertion(memberchk(meta(format, 1, _), Meta)),
    forall(member(meta(_, _, Line), Meta), assertion((integer(Line), Line > 0))).

test(load_kb_arguments_loads_the_exact_paths) :-
    % swipl -g instinctive:load_kb_arguments ENGINE -- x, with a hostile
    % x beside a clean x.pl, refuses x
    fresh_target(Target),
    hostile_lines(Target, Lines),
    valid_lines(Valid),
    engine_file(Engine),
    with_tmp_dir(Dir,
                 ( atomic_list_concat([Dir, '/x'], Hostile),
                   atomic_list_concat([Dir, '/x.pl'], Clean),
                   write_lines(Hostile, Lines),
                   write_lines(Clean, Valid),
                   swipl(['-g', 'instinctive:load_kb_arguments', '-t', halt, Engine, '--', Hostile, Clean],
                         Output, _)
                 )),
    assertion(\+ exists_file(Target)),
    atomic_list_concat([Hostile, ':1: directive refused'], Expected),
    assertion(sub_string(Output, _, _, _, Expected)),
    assertion(sub_string(Output, _, _, _, "loaded KB x (19 rules)")).

:- end_tests(hostile_inputs).
