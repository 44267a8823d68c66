% qlkb knowledge base: task goto_ball, 3000000 episodes, seed 2
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 3000000 --seed 2 --epsilon 0.5 --second-obstacle --side --train-obstacles 12 --train-moving 6 --train-speed-max 0.45 --collision-band learn --out FILE
%
% This file is data: kb_meta/2 and rule/4 facts only. Load it with the instinctive level's
% load_kb/1, e.g.  swipl prolog/instinctive.pl THIS_FILE  (it refuses anything else).
%
% rule(Id, Conditions, robot(action, Action), CF): when every condition is in the percept,
% the robot takes Action. CF of the not-safe and safe-zone rules = (mean reward received
% for the rule's action in training + 4) / 8; the victory and collision rules follow from
% the zone definitions (CF 1).
%
% Parameters:
%   field_length     6.05        field length along x (m), F180 field
%   field_width      4.05        field width along y (m), F180 field
%   robot_radius     0.09        robot radius (m): fits a 0.18 m circle
%   obstacle_radius  0.09        obstacle radius (m)
%   speed            0.5         robot speed (m/s) of every compass move
%   dt               0.1         time step (s); one move covers speed*dt
%   rad_vz           0.1         victory-zone radius around the goal (m)
%   rad_col          0.25        collision-zone radius around the closest obstacle (m)
%   rad_nz           0.5         not-safe-zone radius around the closest obstacle (m)
%   task             goto_ball   the goal whose KB is learned
%   gamma            0.9         discount factor of eq. 4, in [0, 1]
%   learning_rate    1/n         '1/n' (average of targets, 1/visits) or a number in (0, 1]; 1 is the paper's eq. 4
%   exit_update      carry       value of a move from the not-safe into the safe zone: 'carry' on to the next not-safe state (or episode end) through the safe-zone moves, or 'end' with its reward
%   epsilon          0.5         exploration in the not-safe zone: probability of a uniformly random move, else greedy
%   max_steps        600         episode step cap
%   second_obstacle  True        the state holds the sector of the second-closest obstacle within rad_nz, or none
%   side             True        the state tells on which side of the goal's direction the closest obstacle lies: left (counter-clockwise of it, or on its line) or right
%   train_obstacles  12          obstacles in each training episode, 1..32
%   train_moving     6           how many of the training obstacles move (straight, bouncing off the walls)
%   train_speed_max  0.45        fastest moving training obstacle (m/s)
%   collision_band   learn       the collision zone: 'stop' (rule 19, training episodes end there: the paper) or 'learn' (episodes end on contact, the band's states are learned as rules)
%   episodes         3000000     training episodes
%   seed             2           random seed; same seed, same bytes
%
% Training: 2653724 victories, 335673 collisions, 10603 timeouts;
% 85012929 not-safe moves (learned), 134435056 safe moves.
%
% Abstraction: 4 quadrants, second obstacle's sector or none, the obstacle's side of the goal's direction (left, right): 160 states, in the not-safe zone
% and in the collision band (learned: Q-table rows N+1..2N are the band's states).
% Least-visited row: 12, 0 updates; 80 rows never visited.
% Rules: the 160 not-safe states merged into 106 rules and the 160 band states
% into 38 rules, each deciding exactly as the per-state table, plus the safe and victory
% rules: 322 rules before merging, 146 after. A merged rule's CF is the normalised
% mean reward of its action over all its states' visits.

kb_meta(format, 1).
kb_meta(goal, goto_ball).
kb_meta(field_length, 6.05).
kb_meta(field_width, 4.05).
kb_meta(robot_radius, 0.09).
kb_meta(obstacle_radius, 0.09).
kb_meta(speed, 0.5).
kb_meta(dt, 0.1).
kb_meta(rad_vz, 0.1).
kb_meta(rad_col, 0.25).
kb_meta(rad_nz, 0.5).
kb_meta(task, goto_ball).
kb_meta(gamma, 0.9).
kb_meta(learning_rate, '1/n').
kb_meta(exit_update, carry).
kb_meta(epsilon, 0.5).
kb_meta(max_steps, 600).
kb_meta(second_obstacle, true).
kb_meta(side, true).
kb_meta(train_obstacles, 12).
kb_meta(train_moving, 6).
kb_meta(train_speed_max, 0.45).
kb_meta(collision_band, learn).
kb_meta(episodes, 3000000).
kb_meta(seed, 2).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 2653724).
kb_meta(training_collisions, 335673).
kb_meta(training_timeouts, 10603).
kb_meta(states, 160).
kb_meta(rules_before_merging, 322).
kb_meta(rules_after_merging, 146).
kb_meta(least_visited_state, 12).
kb_meta(least_state_visits, 0).
kb_meta(states_never_visited, 80).

% 2 states (1, 2): visited 451377 times, southwest 252747 times with mean reward -0.2629
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r1)],
     robot(action, southwest), 0.4671).

% state 3: visited 69021 times, southeast 38869 times with mean reward -0.3038
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r2), obstacle(side, left)],
     robot(action, southeast), 0.4620).

% state 4: visited 326019 times, southwest 183013 times with mean reward -0.6008
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r2), obstacle(side, right)],
     robot(action, southwest), 0.4249).

% state 5: visited 121782 times, southeast 68267 times with mean reward -0.2166
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r3), obstacle(side, left)],
     robot(action, southeast), 0.4729).

% state 6: visited 66987 times, northwest 37760 times with mean reward -0.2806
rule(rule_5, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r3), obstacle(side, right)],
     robot(action, northwest), 0.4649).

% state 7: visited 570332 times, southwest 318420 times with mean reward -0.6626
rule(rule_6, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r4), obstacle(side, left)],
     robot(action, southwest), 0.4172).

% state 8: visited 46938 times, northwest 26495 times with mean reward -0.3780
rule(rule_7, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r4), obstacle(side, right)],
     robot(action, northwest), 0.4528).

% state 9: visited 4289690 times, southeast 2413050 times with mean reward 0.1350
rule(rule_8, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, none), obstacle(side, left)],
     robot(action, southeast), 0.5169).

% state 10: visited 2551744 times, northwest 1435461 times with mean reward 0.1204
rule(rule_9, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, none), obstacle(side, right)],
     robot(action, northwest), 0.5151).

% 2 states (11, 12): visited 476370 times, southwest 268493 times with mean reward -1.2526
rule(rule_10, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2), obstacle2(quadrant, r1)],
     robot(action, southwest), 0.3434).

% 2 states (13, 14): visited 78122 times, east 44017 times with mean reward 1.2617
rule(rule_11, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2), obstacle2(quadrant, r2)],
     robot(action, east), 0.6577).

% 2 states (15, 16): visited 84342 times, east 47293 times with mean reward 1.4010
rule(rule_12, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2), obstacle2(quadrant, r3)],
     robot(action, east), 0.6751).

% 2 states (17, 18): visited 371387 times, east 208641 times with mean reward -0.0768
rule(rule_13, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2), obstacle2(quadrant, r4)],
     robot(action, east), 0.4904).

% 2 states (19, 20): visited 3858823 times, east 2172448 times with mean reward 1.2421
rule(rule_14, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2), obstacle2(quadrant, none)],
     robot(action, east), 0.6553).

% state 21: visited 61122 times, north 33023 times with mean reward -0.1002
rule(rule_15, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle2(quadrant, r1), obstacle(side, left)],
     robot(action, north), 0.4875).

% state 22: visited 100952 times, east 56495 times with mean reward 0.0025
rule(rule_16, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle2(quadrant, r1), obstacle(side, right)],
     robot(action, east), 0.5003).

% 2 states (23, 24): visited 86403 times, east 48325 times with mean reward 1.3415
rule(rule_17, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle2(quadrant, r2)],
     robot(action, east), 0.6677).

% 2 states (25, 26): visited 21516 times, northeast 10315 times with mean reward 1.8292
rule(rule_18, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle2(quadrant, r3)],
     robot(action, northeast), 0.7286).

% 2 states (27, 28): visited 92335 times, north 51927 times with mean reward 1.1993
rule(rule_19, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle2(quadrant, r4)],
     robot(action, north), 0.6499).

% state 29: visited 325540 times, north 182700 times with mean reward 1.3028
rule(rule_20, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle2(quadrant, none), obstacle(side, left)],
     robot(action, north), 0.6628).

% state 30: visited 504884 times, east 273433 times with mean reward 1.2943
rule(rule_21, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle2(quadrant, none), obstacle(side, right)],
     robot(action, east), 0.6618).

% 2 states (31, 32): visited 743089 times, southwest 417576 times with mean reward -1.2523
rule(rule_22, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4), obstacle2(quadrant, r1)],
     robot(action, southwest), 0.3435).

% 2 states (33, 34): visited 362852 times, north 203694 times with mean reward -0.1166
rule(rule_23, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4), obstacle2(quadrant, r2)],
     robot(action, north), 0.4854).

% 2 states (35, 36): visited 86546 times, north 48365 times with mean reward 1.3369
rule(rule_24, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4), obstacle2(quadrant, r3)],
     robot(action, north), 0.6671).

% 2 states (37, 38): visited 105040 times, north 59183 times with mean reward 1.1810
rule(rule_25, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4), obstacle2(quadrant, r4)],
     robot(action, north), 0.6476).

% 2 states (39, 40): visited 4766929 times, north 2680967 times with mean reward 1.2017
rule(rule_26, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4), obstacle2(quadrant, none)],
     robot(action, north), 0.6502).

% 2 states (41, 42): visited 78522 times, west 43816 times with mean reward 1.2595
rule(rule_27, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1), obstacle2(quadrant, r1)],
     robot(action, west), 0.6574).

% 2 states (43, 44): visited 478120 times, southeast 268831 times with mean reward -1.2621
rule(rule_28, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1), obstacle2(quadrant, r2)],
     robot(action, southeast), 0.3422).

% 2 states (45, 46): visited 368879 times, west 207430 times with mean reward -0.0791
rule(rule_29, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1), obstacle2(quadrant, r3)],
     robot(action, west), 0.4901).

% 2 states (47, 48): visited 89403 times, west 50135 times with mean reward 1.4010
rule(rule_30, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1), obstacle2(quadrant, r4)],
     robot(action, west), 0.6751).

% 2 states (49, 50): visited 3900376 times, west 2192247 times with mean reward 1.2405
rule(rule_31, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1), obstacle2(quadrant, none)],
     robot(action, west), 0.6551).

% state 51: visited 321872 times, southeast 170891 times with mean reward -0.6055
rule(rule_32, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, r1), obstacle(side, left)],
     robot(action, southeast), 0.4243).

% state 52: visited 69275 times, southwest 38901 times with mean reward -0.3132
rule(rule_33, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, r1), obstacle(side, right)],
     robot(action, southwest), 0.4608).

% 2 states (53, 54): visited 464424 times, southeast 260125 times with mean reward -0.2647
rule(rule_34, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, r2)],
     robot(action, southeast), 0.4669).

% state 55: visited 47332 times, northeast 26484 times with mean reward -0.3728
rule(rule_35, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, r3), obstacle(side, left)],
     robot(action, northeast), 0.4534).

% state 56: visited 574782 times, southeast 322855 times with mean reward -0.6765
rule(rule_36, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, r3), obstacle(side, right)],
     robot(action, southeast), 0.4154).

% state 57: visited 72587 times, northeast 40911 times with mean reward -0.2279
rule(rule_37, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, r4), obstacle(side, left)],
     robot(action, northeast), 0.4715).

% state 58: visited 119422 times, southwest 67487 times with mean reward -0.2274
rule(rule_38, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, r4), obstacle(side, right)],
     robot(action, southwest), 0.4716).

% state 59: visited 2562780 times, northeast 1438729 times with mean reward 0.1304
rule(rule_39, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, none), obstacle(side, left)],
     robot(action, northeast), 0.5163).

% state 60: visited 4359387 times, southwest 2452344 times with mean reward 0.1312
rule(rule_40, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, none), obstacle(side, right)],
     robot(action, southwest), 0.5164).

% 2 states (61, 62): visited 364415 times, north 204565 times with mean reward -0.1219
rule(rule_41, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3), obstacle2(quadrant, r1)],
     robot(action, north), 0.4848).

% 2 states (63, 64): visited 753101 times, southeast 423116 times with mean reward -1.2637
rule(rule_42, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3), obstacle2(quadrant, r2)],
     robot(action, southeast), 0.3420).

% 2 states (65, 66): visited 103034 times, north 58027 times with mean reward 1.2069
rule(rule_43, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3), obstacle2(quadrant, r3)],
     robot(action, north), 0.6509).

% 2 states (67, 68): visited 86975 times, north 48952 times with mean reward 1.3606
rule(rule_44, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3), obstacle2(quadrant, r4)],
     robot(action, north), 0.6701).

% 2 states (69, 70): visited 4811682 times, north 2705587 times with mean reward 1.2000
rule(rule_45, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3), obstacle2(quadrant, none)],
     robot(action, north), 0.6500).

% 2 states (71, 72): visited 91623 times, west 43241 times with mean reward 1.2984
rule(rule_46, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle2(quadrant, r1)],
     robot(action, west), 0.6623).

% 2 states (73, 74): visited 157871 times, west 86768 times with mean reward -0.0181
rule(rule_47, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle2(quadrant, r2)],
     robot(action, west), 0.4977).

% state 75: visited 45305 times, north 25387 times with mean reward 1.2519
rule(rule_48, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle2(quadrant, r3), obstacle(side, left)],
     robot(action, north), 0.6565).

% state 76: visited 31295 times, northwest 10173 times with mean reward 1.2613
rule(rule_49, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle2(quadrant, r3), obstacle(side, right)],
     robot(action, northwest), 0.6577).

% state 77: visited 13405 times, west 6618 times with mean reward 1.4104
rule(rule_50, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle2(quadrant, r4), obstacle(side, left)],
     robot(action, west), 0.6763).

% state 78: visited 9336 times, northwest 5214 times with mean reward 1.8554
rule(rule_51, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle2(quadrant, r4), obstacle(side, right)],
     robot(action, northwest), 0.7319).

% state 79: visited 413152 times, northwest 227771 times with mean reward 1.6560
rule(rule_52, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle2(quadrant, none), obstacle(side, left)],
     robot(action, northwest), 0.7070).

% state 80: visited 265290 times, north 149085 times with mean reward 1.2741
rule(rule_53, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle2(quadrant, none), obstacle(side, right)],
     robot(action, north), 0.6593).

% 2 states (81, 82): visited 22906 times, southwest 8608 times with mean reward 1.8334
rule(rule_54, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, r1)],
     robot(action, southwest), 0.7292).

% state 83: visited 33679 times, southwest 18937 times with mean reward 1.2307
rule(rule_55, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, r2), obstacle(side, left)],
     robot(action, southwest), 0.6538).

% state 84: visited 44744 times, south 14829 times with mean reward 1.2057
rule(rule_56, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, r2), obstacle(side, right)],
     robot(action, south), 0.6507).

% 2 states (85, 86): visited 153766 times, west 82725 times with mean reward -0.0132
rule(rule_57, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, r3)],
     robot(action, west), 0.4983).

% state 87: visited 30454 times, west 16923 times with mean reward 1.4537
rule(rule_58, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, r4), obstacle(side, left)],
     robot(action, west), 0.6817).

% state 88: visited 52136 times, southwest 29334 times with mean reward 1.2082
rule(rule_59, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, r4), obstacle(side, right)],
     robot(action, southwest), 0.6510).

% state 89: visited 260478 times, south 145792 times with mean reward 1.2667
rule(rule_60, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, none), obstacle(side, left)],
     robot(action, south), 0.6583).

% state 90: visited 395987 times, southwest 222837 times with mean reward 1.6553
rule(rule_61, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, none), obstacle(side, right)],
     robot(action, southwest), 0.7069).

% 2 states (91, 92): visited 96484 times, south 53971 times with mean reward 1.3734
rule(rule_62, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2), obstacle2(quadrant, r1)],
     robot(action, south), 0.6717).

% 2 states (93, 94): visited 102429 times, south 57700 times with mean reward 1.1819
rule(rule_63, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2), obstacle2(quadrant, r2)],
     robot(action, south), 0.6477).

% 2 states (95, 96): visited 736615 times, northeast 414098 times with mean reward -1.2602
rule(rule_64, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2), obstacle2(quadrant, r3)],
     robot(action, northeast), 0.3425).

% 2 states (97, 98): visited 373893 times, south 210343 times with mean reward -0.0976
rule(rule_65, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2), obstacle2(quadrant, r4)],
     robot(action, south), 0.4878).

% 2 states (99, 100): visited 4780908 times, south 2689050 times with mean reward 1.1978
rule(rule_66, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2), obstacle2(quadrant, none)],
     robot(action, south), 0.6497).

% state 101: visited 119204 times, northwest 66969 times with mean reward -0.2210
rule(rule_67, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, r1), obstacle(side, left)],
     robot(action, northwest), 0.4724).

% state 102: visited 71133 times, southeast 39562 times with mean reward -0.2055
rule(rule_68, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, r1), obstacle(side, right)],
     robot(action, southeast), 0.4743).

% state 103: visited 566405 times, northeast 318649 times with mean reward -0.6678
rule(rule_69, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, r2), obstacle(side, left)],
     robot(action, northeast), 0.4165).

% state 104: visited 46071 times, southeast 25746 times with mean reward -0.3714
rule(rule_70, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, r2), obstacle(side, right)],
     robot(action, southeast), 0.4536).

% 2 states (105, 106): visited 456219 times, northeast 256839 times with mean reward -0.2828
rule(rule_71, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, r3)],
     robot(action, northeast), 0.4646).

% state 107: visited 68795 times, northwest 38808 times with mean reward -0.2754
rule(rule_72, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, r4), obstacle(side, left)],
     robot(action, northwest), 0.4656).

% state 108: visited 282130 times, east 155232 times with mean reward -1.4792
rule(rule_73, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, r4), obstacle(side, right)],
     robot(action, east), 0.3151).

% state 109: visited 4353060 times, northwest 2447667 times with mean reward 0.1394
rule(rule_74, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, none), obstacle(side, left)],
     robot(action, northwest), 0.5174).

% state 110: visited 2484898 times, southeast 1399060 times with mean reward 0.1487
rule(rule_75, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, none), obstacle(side, right)],
     robot(action, southeast), 0.5186).

% 2 states (111, 112): visited 102363 times, west 57686 times with mean reward 1.4310
rule(rule_76, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4), obstacle2(quadrant, r1)],
     robot(action, west), 0.6789).

% 2 states (113, 114): visited 381620 times, west 214636 times with mean reward -0.0662
rule(rule_77, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4), obstacle2(quadrant, r2)],
     robot(action, west), 0.4917).

% 2 states (115, 116): visited 523997 times, northeast 294197 times with mean reward -1.2725
rule(rule_78, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4), obstacle2(quadrant, r3)],
     robot(action, northeast), 0.3409).

% 2 states (117, 118): visited 83642 times, west 46885 times with mean reward 1.2787
rule(rule_79, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4), obstacle2(quadrant, r4)],
     robot(action, west), 0.6598).

% 2 states (119, 120): visited 3973522 times, west 2234412 times with mean reward 1.2627
rule(rule_80, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4), obstacle2(quadrant, none)],
     robot(action, west), 0.6578).

% 2 states (121, 122): visited 102904 times, south 57767 times with mean reward 1.2055
rule(rule_81, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1), obstacle2(quadrant, r1)],
     robot(action, south), 0.6507).

% 2 states (123, 124): visited 88678 times, south 49796 times with mean reward 1.3323
rule(rule_82, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1), obstacle2(quadrant, r2)],
     robot(action, south), 0.6665).

% 2 states (125, 126): visited 365674 times, south 205742 times with mean reward -0.1130
rule(rule_83, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1), obstacle2(quadrant, r3)],
     robot(action, south), 0.4859).

% 2 states (127, 128): visited 751229 times, northwest 422251 times with mean reward -1.2532
rule(rule_84, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1), obstacle2(quadrant, r4)],
     robot(action, northwest), 0.3433).

% 2 states (129, 130): visited 4772734 times, south 2685719 times with mean reward 1.2032
rule(rule_85, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1), obstacle2(quadrant, none)],
     robot(action, south), 0.6504).

% 2 states (131, 132): visited 88579 times, south 45703 times with mean reward 1.1905
rule(rule_86, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle2(quadrant, r1)],
     robot(action, south), 0.6488).

% state 133: visited 12699 times, southeast 6984 times with mean reward 1.8121
rule(rule_87, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle2(quadrant, r2), obstacle(side, left)],
     robot(action, southeast), 0.7265).

% state 134: visited 9057 times, east 4820 times with mean reward 1.6558
rule(rule_88, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle2(quadrant, r2), obstacle(side, right)],
     robot(action, east), 0.7070).

% 2 states (135, 136): visited 84772 times, east 45827 times with mean reward 1.3375
rule(rule_89, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle2(quadrant, r3)],
     robot(action, east), 0.6672).

% 2 states (137, 138): visited 157281 times, east 86851 times with mean reward -0.0093
rule(rule_90, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle2(quadrant, r4)],
     robot(action, east), 0.4988).

% state 139: visited 508581 times, east 286346 times with mean reward 1.2942
rule(rule_91, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle2(quadrant, none), obstacle(side, left)],
     robot(action, east), 0.6618).

% state 140: visited 326632 times, south 183436 times with mean reward 1.2860
rule(rule_92, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle2(quadrant, none), obstacle(side, right)],
     robot(action, south), 0.6608).

% 2 states (141, 142): visited 371114 times, east 208830 times with mean reward -0.0784
rule(rule_93, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3), obstacle2(quadrant, r1)],
     robot(action, east), 0.4902).

% 2 states (143, 144): visited 84825 times, east 47510 times with mean reward 1.3974
rule(rule_94, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3), obstacle2(quadrant, r2)],
     robot(action, east), 0.6747).

% 2 states (145, 146): visited 79643 times, east 44764 times with mean reward 1.2219
rule(rule_95, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3), obstacle2(quadrant, r3)],
     robot(action, east), 0.6527).

% 2 states (147, 148): visited 486183 times, northwest 273207 times with mean reward -1.2693
rule(rule_96, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3), obstacle2(quadrant, r4)],
     robot(action, northwest), 0.3413).

% 2 states (149, 150): visited 3907243 times, east 2197037 times with mean reward 1.2397
rule(rule_97, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3), obstacle2(quadrant, none)],
     robot(action, east), 0.6550).

% state 151: visited 47174 times, southwest 26604 times with mean reward -0.3572
rule(rule_98, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle2(quadrant, r1), obstacle(side, left)],
     robot(action, southwest), 0.4553).

% state 152: visited 573220 times, northwest 321499 times with mean reward -0.6611
rule(rule_99, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle2(quadrant, r1), obstacle(side, right)],
     robot(action, northwest), 0.4174).

% state 153: visited 75157 times, southwest 42271 times with mean reward -0.2215
rule(rule_100, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle2(quadrant, r2), obstacle(side, left)],
     robot(action, southwest), 0.4723).

% state 154: visited 115881 times, northeast 65223 times with mean reward -0.2282
rule(rule_101, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle2(quadrant, r2), obstacle(side, right)],
     robot(action, northeast), 0.4715).

% state 155: visited 328970 times, northwest 185243 times with mean reward -0.5987
rule(rule_102, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle2(quadrant, r3), obstacle(side, left)],
     robot(action, northwest), 0.4252).

% state 156: visited 69532 times, northeast 37944 times with mean reward -0.3021
rule(rule_103, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle2(quadrant, r3), obstacle(side, right)],
     robot(action, northeast), 0.4622).

% 2 states (157, 158): visited 460967 times, northwest 259159 times with mean reward -0.2759
rule(rule_104, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle2(quadrant, r4)],
     robot(action, northwest), 0.4655).

% state 159: visited 2574033 times, southwest 1445847 times with mean reward 0.1313
rule(rule_105, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle2(quadrant, none), obstacle(side, left)],
     robot(action, southwest), 0.5164).

% state 160: visited 4325166 times, northeast 2429604 times with mean reward 0.1307
rule(rule_106, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle2(quadrant, none), obstacle(side, right)],
     robot(action, northeast), 0.5163).

% 2 states (1, 2) in the collision band: visited 12368 times, southwest 6825 times with mean reward -0.4593
rule(rule_107, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r1)],
     robot(action, southwest), 0.4426).

% 2 states (3, 4) in the collision band: visited 11884 times, southwest 6397 times with mean reward -0.4590
rule(rule_108, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r2)],
     robot(action, southwest), 0.4426).

% 2 states (5, 6) in the collision band: visited 15391 times, southwest 8541 times with mean reward -0.9055
rule(rule_109, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r3)],
     robot(action, southwest), 0.3868).

% state 7 in the collision band: visited 10308 times, southwest 5822 times with mean reward -0.5251
rule(rule_110, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r4), obstacle(side, left)],
     robot(action, southwest), 0.4344).

% state 8 in the collision band: visited 3436 times, west 969 times with mean reward -0.6130
rule(rule_111, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, r4), obstacle(side, right)],
     robot(action, west), 0.4234).

% 2 states (9, 10) in the collision band: visited 200749 times, southwest 112794 times with mean reward -0.2764
rule(rule_112, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r1), obstacle2(quadrant, none)],
     robot(action, southwest), 0.4655).

% 10 states (41, 42, 43, 44, 45, 46, 47, 48, ... 50) in the collision band: visited 139570 times, southwest 78273 times with mean reward -0.4634
rule(rule_113, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, southwest), 0.4421).

% state 81 in the collision band: visited 860 times, southwest 365 times with mean reward -0.2110
rule(rule_114, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, r1), obstacle(side, left)],
     robot(action, southwest), 0.4736).

% state 83 in the collision band: visited 2722 times, southwest 1104 times with mean reward -0.6549
rule(rule_115, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, r2), obstacle(side, left)],
     robot(action, southwest), 0.4181).

% state 85 in the collision band: visited 4823 times, west 2633 times with mean reward -1.0011
rule(rule_116, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, r3), obstacle(side, left)],
     robot(action, west), 0.3749).

% state 87 in the collision band: visited 2450 times, west 1343 times with mean reward -0.6761
rule(rule_117, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, r4), obstacle(side, left)],
     robot(action, west), 0.4155).

% state 89 in the collision band: visited 11089 times, southwest 5915 times with mean reward -0.1682
rule(rule_118, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r1), obstacle2(quadrant, none), obstacle(side, left)],
     robot(action, southwest), 0.4790).

% 5 states (82, 84, 86, 88, 90) in the collision band: visited 30577 times, southwest 16755 times with mean reward -0.4869
rule(rule_119, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r1), obstacle(side, right)],
     robot(action, southwest), 0.4391).

% 10 states (121, 122, 123, 124, 125, 126, 127, 128, ... 130) in the collision band: visited 138591 times, southwest 77180 times with mean reward -0.4779
rule(rule_120, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, southwest), 0.4403).

% 8 states (11, 12, 51, 52, 91, 92, 131, 132) in the collision band: visited 44752 times, southeast 24935 times with mean reward -0.4279
rule(rule_121, [robot(zone, collision), obstacle(quadrant, r2), obstacle2(quadrant, r1)],
     robot(action, southeast), 0.4465).

% 8 states (13, 14, 53, 54, 93, 94, 133, 134) in the collision band: visited 25685 times, southeast 14334 times with mean reward -0.3736
rule(rule_122, [robot(zone, collision), obstacle(quadrant, r2), obstacle2(quadrant, r2)],
     robot(action, southeast), 0.4533).

% 8 states (15, 16, 55, 56, 95, 96, 135, 136) in the collision band: visited 46890 times, southeast 26045 times with mean reward -0.4439
rule(rule_123, [robot(zone, collision), obstacle(quadrant, r2), obstacle2(quadrant, r3)],
     robot(action, southeast), 0.4445).

% 2 states (17, 18) in the collision band: visited 20398 times, southeast 11303 times with mean reward -1.0222
rule(rule_124, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r2), obstacle2(quadrant, r4)],
     robot(action, southeast), 0.3722).

% state 57 in the collision band: visited 5624 times, east 3216 times with mean reward -0.9860
rule(rule_125, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, r4), obstacle(side, left)],
     robot(action, east), 0.3767).

% state 58 in the collision band: visited 8813 times, southeast 4922 times with mean reward -0.8716
rule(rule_126, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r2), obstacle2(quadrant, r4), obstacle(side, right)],
     robot(action, southeast), 0.3911).

% 2 states (97, 98) in the collision band: visited 21523 times, southeast 11990 times with mean reward -1.0930
rule(rule_127, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r2), obstacle2(quadrant, r4)],
     robot(action, southeast), 0.3634).

% state 137 in the collision band: visited 6706 times, southeast 3633 times with mean reward -0.9758
rule(rule_128, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r2), obstacle2(quadrant, r4), obstacle(side, left)],
     robot(action, southeast), 0.3780).

% state 138 in the collision band: visited 5152 times, east 2842 times with mean reward -1.0605
rule(rule_129, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r2), obstacle2(quadrant, r4), obstacle(side, right)],
     robot(action, east), 0.3674).

% 8 states (19, 20, 59, 60, 99, 100, 139, 140) in the collision band: visited 411608 times, southeast 231588 times with mean reward -0.3076
rule(rule_130, [robot(zone, collision), obstacle(quadrant, r2), obstacle2(quadrant, none)],
     robot(action, southeast), 0.4615).

% 8 states (21, 22, 61, 62, 101, 102, 141, 142) in the collision band: visited 68594 times, northeast 34427 times with mean reward -0.9932
rule(rule_131, [robot(zone, collision), obstacle(quadrant, r3), obstacle2(quadrant, r1)],
     robot(action, northeast), 0.3758).

% 2 states (23, 24) in the collision band: visited 7204 times, northeast 4033 times with mean reward -0.4733
rule(rule_132, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r3), obstacle2(quadrant, r2)],
     robot(action, northeast), 0.4408).

% 2 states (63, 64) in the collision band: visited 20431 times, northeast 11417 times with mean reward -0.3822
rule(rule_133, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r3), obstacle2(quadrant, r2)],
     robot(action, northeast), 0.4522).

% state 103 in the collision band: visited 9709 times, northeast 5487 times with mean reward -0.5096
rule(rule_134, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, r2), obstacle(side, left)],
     robot(action, northeast), 0.4363).

% state 104 in the collision band: visited 3359 times, east 1885 times with mean reward -0.6111
rule(rule_135, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, r2), obstacle(side, right)],
     robot(action, east), 0.4236).

% 2 states (143, 144) in the collision band: visited 6566 times, northeast 3698 times with mean reward -0.4611
rule(rule_136, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r3), obstacle2(quadrant, r2)],
     robot(action, northeast), 0.4424).

% state 25 in the collision band: visited 835 times, east 473 times with mean reward -0.3488
rule(rule_137, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r3), obstacle2(quadrant, r3), obstacle(side, left)],
     robot(action, east), 0.4564).

% state 26 in the collision band: visited 1224 times, northeast 651 times with mean reward -0.1628
rule(rule_138, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r3), obstacle2(quadrant, r3), obstacle(side, right)],
     robot(action, northeast), 0.4796).

% 2 states (65, 66) in the collision band: visited 5696 times, northeast 3239 times with mean reward -0.3266
rule(rule_139, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r3), obstacle2(quadrant, r3)],
     robot(action, northeast), 0.4592).

% 2 states (105, 106) in the collision band: visited 13031 times, northeast 7155 times with mean reward -0.4583
rule(rule_140, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r3), obstacle2(quadrant, r3)],
     robot(action, northeast), 0.4427).

% 2 states (145, 146) in the collision band: visited 5051 times, northeast 2816 times with mean reward -0.2862
rule(rule_141, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r3), obstacle2(quadrant, r3)],
     robot(action, northeast), 0.4642).

% 8 states (27, 28, 67, 68, 107, 108, 147, 148) in the collision band: visited 46201 times, northeast 25495 times with mean reward -0.4232
rule(rule_142, [robot(zone, collision), obstacle(quadrant, r3), obstacle2(quadrant, r4)],
     robot(action, northeast), 0.4471).

% 8 states (29, 30, 69, 70, 109, 110, 149, 150) in the collision band: visited 412231 times, northeast 231295 times with mean reward -0.3158
rule(rule_143, [robot(zone, collision), obstacle(quadrant, r3), obstacle2(quadrant, none)],
     robot(action, northeast), 0.4605).

% 40 states (31, 32, 33, 34, 35, 36, 37, 38, ... 160) in the collision band: visited 590128 times, northwest 328515 times with mean reward -0.4141
rule(rule_144, [robot(zone, collision), obstacle(quadrant, r4)],
     robot(action, northwest), 0.4482).

% safe zone: 134435056 moves towards the target, mean reward -0.0348
rule(rule_145, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.4956).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_146, [robot(zone, victory)],
     robot(action, success), 1.0000).
