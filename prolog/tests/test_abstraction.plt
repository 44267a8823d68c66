/*  Tests for KBs of other state abstractions than the paper's
    (kb_meta sectors, rings, motion, second_obstacle): the reader's
    vocabulary and coverage checks, and decisions over the new facts.

        swipl -g run_tests -t halt prolog/tests/test_abstraction.plt
*/

:- module(test_abstraction, []).

:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module('../instinctive').

:- dynamic test_dir/1.

:- prolog_load_context(directory, Dir),
   retractall(test_dir(_)),
   assertz(test_dir(Dir)).

fixture(Name, Path) :-
    test_dir(Dir),
    atomic_list_concat([Dir, '/fixtures/', Name, '.pl'], Path).

has_problem(Problems, Line, Sub) :-
    member(problem(Line, Msg), Problems),
    sub_string(Msg, _, _, _, Sub),
    !.

percept(T, O, Ring, Motion,
        [robot(zone, not_safe), target(quadrant, T), obstacle(quadrant, O),
         obstacle(ring, Ring), obstacle(motion, Motion), target(direction, east)]).

:- begin_tests(abstraction_reader).

test(merged_kb_of_another_abstraction_is_valid_and_strict) :-
    fixture(abstraction, Path),
    check_kb(Path, Problems),
    assertion(Problems == []),
    lint_kb(Path, [strict(true)], Strict, Notes, _),
    assertion(Strict == []),
    assertion(Notes == []).

test(a_gap_in_the_product_of_the_features_is_a_problem) :-
    fixture(abstraction_gap, Path),
    check_kb(Path, Problems),
    assertion(has_problem(Problems, 0, "no rule for 4 of the 96 not-safe states")),
    assertion(has_problem(Problems, 0, "(r1 r4 far static)")).

test(overlapping_cubes_are_notes_and_strict_problems) :-
    fixture(abstraction_overlap, Path),
    lint_kb(Path, [], Problems, Notes, _),
    assertion(Problems == []),
    assertion(has_problem(Notes, 23, "far_receding (line 13) and extra (line 23)")),
    lint_kb(Path, [strict(true)], Strict, _, _),
    assertion(has_problem(Strict, 23, "more than one rule: near (line 10) and extra (line 23) overlap")).

test(conditions_outside_the_abstraction_are_refused_on_their_lines) :-
    fixture(abstraction_misfit, Path),
    check_kb(Path, Problems),
    assertion(has_problem(Problems, 7, "condition target(quadrant, r1) does not fit the KB's abstraction")),
    assertion(has_problem(Problems, 7, "target(sector, s1|s2|s3|s4|s5|s6|s7|s8)")),
    assertion(has_problem(Problems, 8, "condition obstacle(ring, middle) does not fit")),
    assertion(has_problem(Problems, 9, "condition obstacle(motion, static) does not fit")),
    assertion(has_problem(Problems, 11, "more than one ring condition")),
    assertion(has_problem(Problems, 12, "a safe rule must not test quadrants, sectors, rings")).

test(abstraction_values_are_checked) :-
    fixture(abstraction_bad_meta, Path),
    check_kb(Path, Problems),
    assertion(has_problem(Problems, 4, "kb_meta sectors must be one of 4, 8, got 6")),
    assertion(has_problem(Problems, 5, "kb_meta motion must be one of true, false, got yes")).

test(the_paper_abstraction_refuses_the_new_vocabulary) :-
    tmp_file_stream(text, Path, Out),
    format(Out, "kb_meta(format, 1).~nkb_meta(goal, goto_ball).~n", []),
    format(Out, "rule(a, [robot(zone, not_safe), obstacle(ring, near)], robot(action, north), 0.5).~n", []),
    format(Out, "rule(b, [robot(zone, not_safe)], robot(action, north), 0.4).~n", []),
    format(Out, "rule(c, [robot(zone, safe)], robot(action, north), 0.4).~n", []),
    format(Out, "rule(d, [robot(zone, victory)], robot(action, success), 1).~n", []),
    format(Out, "rule(e, [robot(zone, collision)], robot(action, stop), 1).~n", []),
    close(Out),
    check_kb(Path, Problems),
    delete_file(Path),
    assertion(has_problem(Problems, 3, "condition obstacle(ring, near) does not fit")).

test(unknown_values_of_the_new_facts_are_named) :-
    tmp_file_stream(text, Path, Out),
    format(Out, "rule(a, [robot(zone, not_safe), obstacle(ring, close), obstacle(motion, fast), target(sector, s9), obstacle2(sector, r1)], robot(action, north), 0.5).~n", []),
    close(Out),
    check_kb(Path, Problems),
    delete_file(Path),
    assertion(has_problem(Problems, 1, "unknown ring in condition obstacle(ring, close)")),
    assertion(has_problem(Problems, 1, "unknown motion in condition obstacle(motion, fast)")),
    assertion(has_problem(Problems, 1, "unknown sector in condition target(sector, s9)")),
    assertion(has_problem(Problems, 1, "unknown second obstacle in condition obstacle2(sector, r1)")).

test(a_side_kb_is_checked_and_decided_by_the_side) :-
    % quadrants and the side (kb_meta(side, true)): 32 not-safe states, each side a cube
    tmp_file_stream(text, Path, Out),
    format(Out, "kb_meta(format, 1).~nkb_meta(goal, goto_ball).~nkb_meta(side, true).~n", []),
    format(Out, "rule(l, [robot(zone, not_safe), obstacle(side, left)], robot(action, southeast), 0.5).~n", []),
    format(Out, "rule(r, [robot(zone, not_safe), obstacle(side, right)], robot(action, northeast), 0.5).~n", []),
    format(Out, "rule(s, [robot(zone, safe), target(direction, X)], robot(action, X), 0.4).~n", []),
    format(Out, "rule(v, [robot(zone, victory)], robot(action, success), 1).~n", []),
    format(Out, "rule(c, [robot(zone, collision)], robot(action, stop), 1).~n", []),
    close(Out),
    lint_kb(Path, [strict(true)], Problems, Notes, _),
    assertion(Problems == []),
    assertion(Notes == []),
    file_base_name(Path, Base),
    file_name_extension(Name, _, Base),
    load_kb(Path),
    decide(Name, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(side, right),
                  target(direction, east)], Action, _, Rule),
    unload_kb(Name),
    delete_file(Path),
    assertion(Action-Rule == northeast-r).

test(side_conditions_are_checked) :-
    % a gap (no right rule), an unknown side, and the side in a KB without it
    tmp_file_stream(text, Path, Out),
    format(Out, "kb_meta(format, 1).~nkb_meta(goal, goto_ball).~nkb_meta(side, true).~n", []),
    format(Out, "rule(l, [robot(zone, not_safe), obstacle(side, left)], robot(action, southeast), 0.5).~n", []),
    format(Out, "rule(u, [robot(zone, not_safe), obstacle(side, up)], robot(action, north), 0.5).~n", []),
    format(Out, "rule(s, [robot(zone, safe), target(direction, X)], robot(action, X), 0.4).~n", []),
    format(Out, "rule(v, [robot(zone, victory)], robot(action, success), 1).~n", []),
    format(Out, "rule(c, [robot(zone, collision), obstacle(side, left)], robot(action, stop), 1).~n", []),
    close(Out),
    check_kb(Path, Problems),
    delete_file(Path),
    assertion(has_problem(Problems, 5, "unknown side in condition obstacle(side, up); sides are left, right")),
    assertion(has_problem(Problems, 0, "no rule for 16 of the 32 not-safe states")),
    assertion(has_problem(Problems, 8, "a collision rule must not test")),
    tmp_file_stream(text, Path2, Out2),
    format(Out2, "kb_meta(format, 1).~nkb_meta(goal, goto_ball).~nkb_meta(sectors, 8).~n", []),
    format(Out2, "rule(a, [robot(zone, not_safe), obstacle(side, left)], robot(action, north), 0.5).~n", []),
    close(Out2),
    check_kb(Path2, Problems2),
    delete_file(Path2),
    assertion(has_problem(Problems2, 4, "condition obstacle(side, left) does not fit the KB's abstraction")).

:- end_tests(abstraction_reader).

:- begin_tests(abstraction_decisions, [setup(load_abstraction_kb), cleanup(unload_kb(abstraction))]).

load_abstraction_kb :-
    fixture(abstraction, Path),
    load_kb(Path).

test(decides_by_ring_and_motion) :-
    percept(r1, r3, near, approaching, P1),
    decide(abstraction, P1, A1, _, R1),
    assertion(A1-R1 == south-near),
    percept(r2, r3, far, static, P2),
    decide(abstraction, P2, A2, CF2, R2),
    assertion(A2-R2 == northeast-far_static_r3),
    assertion(CF2 =:= 0.65),
    percept(r4, r4, far, receding, P3),
    decide(abstraction, P3, A3, _, R3),
    assertion(A3-R3 == north-far_receding).

test(every_state_of_the_product_is_decided_by_exactly_one_rule) :-
    forall(( member(T, [r1, r2, r3, r4]), member(O, [r1, r2, r3, r4]),
             member(Ring, [near, far]), member(M, [approaching, receding, static]) ),
           ( percept(T, O, Ring, M, P),
             explain(abstraction, P, explanation(_, match(_, _, _, _), Losers)),
             assertion(Losers == []) )).

test(explain_names_the_new_conditions) :-
    percept(r1, r2, far, approaching, P),
    explain(abstraction, P, explanation(abstraction, match(Id, Action, _, Support), _)),
    assertion(Id-Action == far_approaching-west),
    assertion(memberchk(met(obstacle(motion, approaching), obstacle(motion, approaching)), Support)).

test(why_not_lists_the_unmet_new_conditions) :-
    percept(r1, r2, near, receding, P),
    why_not(abstraction, P, far_static_r2, Unmet),
    assertion(Unmet == [obstacle(ring, far), obstacle(motion, static)]).

test(kb_summary_gives_the_other_conditions) :-
    kb_summary(abstraction, _, Rules),
    assertion(memberchk(rule(far_static_r1, not_safe, none, r1, southwest, _, none, 4,
                             [obstacle(ring, far), obstacle(motion, static)]), Rules)).

test(sector_rules_are_indexed_and_other_sectors_fall_back, [cleanup(unload_kb(Name))]) :-
    tmp_file_stream(text, Path, Out),
    format(Out, "kb_meta(format, 1).~nkb_meta(goal, goto_ball).~nkb_meta(sectors, 8).~n", []),
    format(Out, "rule(s1, [robot(zone, not_safe), target(sector, s1)], robot(action, east), 0.9).~n", []),
    format(Out, "rule(o4, [robot(zone, not_safe), obstacle(sector, s4)], robot(action, south), 0.8).~n", []),
    format(Out, "rule(all, [robot(zone, not_safe)], robot(action, north), 0.5).~n", []),
    format(Out, "rule(go, [robot(zone, safe), target(direction, X)], robot(action, X), 0.5).~n", []),
    format(Out, "rule(won, [robot(zone, victory)], robot(action, success), 1).~n", []),
    format(Out, "rule(halt, [robot(zone, collision)], robot(action, stop), 1).~n", []),
    close(Out),
    load_kb(Path),
    file_base_name(Path, Base),
    file_name_extension(Name, _, Base),
    delete_file(Path),
    D = target(direction, east),
    decide(Name, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s4), D], A1, _, _),
    decide(Name, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s4), D], A2, _, _),
    decide(Name, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s2), D], A3, _, _),
    decide(Name, [robot(zone, not_safe), target(sector, s9), obstacle(sector, s7), D], A4, _, _),
    decide(Name, [robot(zone, not_safe), obstacle(sector, S), D], A5, _, R5),   % unknown sector: a scan
    assertion([A1, A2, A3, A4] == [east, south, north, north]),
    assertion(A5-R5-S == south-o4-s4).

:- end_tests(abstraction_decisions).
