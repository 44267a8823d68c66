/*  Tests for the user meta-rules of the cognitive level: the hook
    cognitive:user_meta_rule/9 (prolog/cognitive.pl) and the loader
    user_meta:load_meta_rules/2 (prolog/user_meta.pl).

    Run from any directory with

        swipl -g run_tests -t halt prolog/tests/test_user_meta.plt

    The missions use the shipped goto_ball_500000 KB, without the world
    option, so that only the meta-rules that need no geometry can fire:
    in the victory zone the KB concludes success (rule_18) and the
    built-in meta-rule goal_reached fires; in the safe zone rule_17 moves
    towards the target and no built-in meta-rule fires.
*/

:- module(test_user_meta, []).

:- use_module(library(plunit)).
:- use_module(library(lists)).
:- use_module('../instinctive').
:- use_module('../cognitive').
:- use_module('../user_meta').

:- dynamic test_dir/1.

:- prolog_load_context(directory, Dir),
   retractall(test_dir(_)),
   assertz(test_dir(Dir)).

load_goal_kb :-
    test_dir(Dir),
    atomic_list_concat([Dir, '/../../kbs/goto_ball_500000.pl'], Path),
    load_kb(Path).

mission(Agent) :-
    start_mission(Agent, [goal(ball, goto_ball_500000), goal(post, goto_ball_500000)], []).

victory([robot(zone, victory), target(quadrant, r1), obstacle(quadrant, r3),
         target(direction, east)]).
safe([robot(zone, safe), target(quadrant, r1), obstacle(quadrant, r3),
      target(direction, east)]).

situation(T, [tick(T), danger_quadrants(0), closest(static), approaching(false),
              progress(true), obstacle(direction, west)]).

no_user_rules :-
    retractall(cognitive:user_meta_rule(_, _, _, _, _, _, _, _, _)).

%   Test meta-rules, asserted (the hook is dynamic as well as multifile).

hold_rule(Priority, Name) :-
    assertz((cognitive:user_meta_rule(Priority, Name, _, _, _, Mode, _, Mode, hold(held)))).

tmp_file_with(Text, File) :-
    tmp_file_stream(File, Out, [extension(pl)]),
    write(Out, Text),
    close(Out).

:- begin_tests(user_meta_rule, [ setup(load_goal_kb),
                                 cleanup(no_user_rules)
                               ]).

test(without_user_rules_goal_reached_fires,
     [setup(no_user_rules), true(Events = [event(goal_reached, _)])]) :-
    mission(u1),
    victory(P), situation(0, S),
    tick(u1, P, S, command(_, Advance, _, _, _, _, Events0)),
    assertion(Advance == true),
    Events0 = Events.

test(first_priority_fires_before_the_built_in_meta_rules,
     [setup((no_user_rules, hold_rule(first, pause)))]) :-
    mission(u2),
    victory(P), situation(0, S),
    tick(u2, P, S, command(Action, Advance, KB, Rule, _, Mode, Events)),
    assertion(Action-Advance-Rule-Mode == stop-false-pause-go),
    assertion(KB == goto_ball_500000),
    assertion(Events == [event(pause, held)]),
    mission_log(u2, Log),
    assertion(Log == [event(0, pause, held)]).

test(last_priority_gives_way_to_a_built_in_meta_rule,
     [setup((no_user_rules, hold_rule(last, pause)))]) :-
    mission(u3),
    victory(P), situation(0, S),
    tick(u3, P, S, command(_, Advance, _, _, _, _, Events)),
    assertion(Advance == true),
    assertion(\+ memberchk(event(pause, _), Events)).

test(last_priority_fires_where_no_built_in_meta_rule_does,
     [setup((no_user_rules, hold_rule(last, pause)))]) :-
    mission(u4),
    safe(P), situation(0, S),
    tick(u4, P, S, command(Action, _, _, Rule, _, _, Events)),
    assertion(Action-Rule == stop-pause),
    assertion(Events == [event(pause, held)]).

test(no_user_rule_keeps_the_kb_decision, [setup(no_user_rules)]) :-
    mission(u5),
    safe(P), situation(0, S),
    tick(u5, P, S, command(Action, _, _, Rule, _, _, Events)),
    assertion(Action-Rule == east-rule_17),
    assertion(Events == []).

test(switch_effect_changes_the_mode_and_asks_again,
     [setup(( no_user_rules,
              assertz((cognitive:user_meta_rule(first, to_wait, _, _, _, go, _, wait,
                                                 switch(go, wait))))
            ))]) :-
    mission(u6),
    safe(P), situation(0, S),
    tick(u6, P, S, command(Action, _, _, _, _, _, Events)),
    % in wait, the KB does not say stop: the built-in `cleared` switches back
    assertion(Events = [event(to_wait, 'go -> wait'), event(cleared, _)]),
    assertion(Action == east).

test(push_ahead_pushes_the_waypoints_as_subgoals,
     [setup(( no_user_rules,
              assertz((cognitive:user_meta_rule(first, via, _, _, _, go, _, subgoal,
                                                 push_ahead([p(1.0, 2.0)]))))
            ))]) :-
    mission(u8),
    safe(P), situation(0, S),
    tick(u8, P, S, command(_, _, _, _, _, Mode, [event(via, _)|_])),
    mission_state(u8, state(_, [First|_])),
    assertion(First == subgoal(1.0, 2.0)),
    assertion(Mode \== go).

test(push_ahead_of_no_waypoints_is_refused,
     [ setup(( no_user_rules,
               assertz((cognitive:user_meta_rule(first, via, _, _, _, go, _, subgoal, push_ahead([]))))
             )),
       error(domain_error(user_meta_rule(name, new_mode, effect), user_meta_rule(via, subgoal, push_ahead([]))))
     ]) :-
    mission(u9),
    safe(P), situation(0, S),
    tick(u9, P, S, _).

test(an_unknown_effect_is_an_error_naming_the_rule,
     [ setup(( no_user_rules,
               assertz((cognitive:user_meta_rule(first, bad, _, _, _, Mode, _, Mode, fly(away))))
             )),
       error(domain_error(user_meta_rule(name, new_mode, effect), user_meta_rule(bad, go, fly(away))))
     ]) :-
    mission(u7),
    safe(P), situation(0, S),
    tick(u7, P, S, _).

test(a_built_in_name_is_refused,
     [ setup(( no_user_rules, hold_rule(first, goal_reached) )),
       error(domain_error(user_meta_rule(name, new_mode, effect), _))
     ]) :-
    mission(u8),
    safe(P), situation(0, S),
    tick(u8, P, S, _).

:- end_tests(user_meta_rule).

:- begin_tests(load_meta_rules, [ setup(load_goal_kb),
                                  cleanup(no_user_rules)
                                ]).

test(loads_a_file_and_counts_its_rules, [setup(no_user_rules), true(N == 2)]) :-
    tmp_file_with("cognitive:user_meta_rule(first, a, _, _, _, M, _, M, hold(a)).\n\c
                   cognitive:user_meta_rule(last, b, _, _, _, M, _, M, hold(b)).\n", File),
    load_meta_rules(File, ok(N, Warnings)),
    assertion(Warnings == []),
    mission(l1),
    safe(P), situation(0, S),
    tick(l1, P, S, command(_, _, _, Rule, _, _, _)),
    assertion(Rule == a).

test(syntax_error_with_its_line, [setup(no_user_rules)]) :-
    tmp_file_with("cognitive:user_meta_rule(first, a, _, _, _, M, _, M, hold(a)).\n\n\c
                   oops(X :- .\n", File),
    load_meta_rules(File, Result),
    assertion(Result = invalid([problem(3, _)])),
    Result = invalid([problem(3, Msg)]),
    assertion(sub_string(Msg, _, _, _, "Syntax error")),
    % nothing of the refused file stays loaded
    assertion(\+ clause(cognitive:user_meta_rule(_, a, _, _, _, _, _, _, _), _)).

test(failing_directive_is_an_error, [setup(no_user_rules)]) :-
    tmp_file_with("cognitive:user_meta_rule(first, a, _, _, _, M, _, M, hold(a)).\n:- fail.\n", File),
    load_meta_rules(File, invalid(Problems)),
    assertion(Problems = [problem(2, _)]).

test(file_without_user_rules_is_refused, [setup(no_user_rules)]) :-
    tmp_file_with("meta_rule(a, b).\n", File),
    load_meta_rules(File, invalid([problem(0, Msg)])),
    assertion(sub_string(Msg, _, _, _, "defines no cognitive:user_meta_rule/9 clause")).

test(warnings_are_reported_with_their_line, [setup(no_user_rules)]) :-
    tmp_file_with("cognitive:user_meta_rule(first, a, _, _, _, M, _, M, hold(a)).\nhelper(X) :- true.\n", File),
    load_meta_rules(File, ok(1, [problem(2, Msg)])),
    assertion(sub_string(Msg, _, _, _, "Singleton")).

test(missing_file, [true(R = invalid([problem(0, _)]))]) :-
    load_meta_rules('/nonexistent/qlkb_meta.pl', R).

test(reloading_replaces_the_clauses, [setup(no_user_rules), true(N == 1)]) :-
    tmp_file_with("cognitive:user_meta_rule(first, a, _, _, _, M, _, M, hold(a)).\n", File),
    load_meta_rules(File, ok(1, _)),
    load_meta_rules(File, ok(_, _)),
    aggregate_all(count, clause(cognitive:user_meta_rule(_, _, _, _, _, _, _, _, _), _), N).

:- end_tests(load_meta_rules).
