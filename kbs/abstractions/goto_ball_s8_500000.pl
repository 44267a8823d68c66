% qlkb knowledge base: task goto_ball, 500000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 500000 --seed 1 --sectors 8 --out FILE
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
%   epsilon          1.0         exploration in the not-safe zone: probability of a uniformly random move, else greedy
%   max_steps        600         episode step cap
%   sectors          8           sectors of the goal's and obstacles' directions: 4 quadrants (the paper) or 8 sectors of 45 degrees
%   episodes         500000      training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 464966 victories, 35034 collisions, 0 timeouts;
% 2395975 not-safe moves (learned), 24973266 safe moves.
%
% Abstraction: 8 sectors: 64 not-safe states.
% Least-visited state: 42, 1565 updates; 0 states never visited.
% Rules: 64 not-safe states merged into 64 rules that decide exactly
% as the per-state table (each state is matched by exactly one rule), plus the 3 zone
% rules: 67 rules before merging, 67 after. A merged rule's CF
% is the normalised mean reward of its action over all its states' visits.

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
kb_meta(epsilon, 1.0).
kb_meta(max_steps, 600).
kb_meta(sectors, 8).
kb_meta(episodes, 500000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 464966).
kb_meta(training_collisions, 35034).
kb_meta(training_timeouts, 0).
kb_meta(states, 64).
kb_meta(rules_before_merging, 67).
kb_meta(rules_after_merging, 67).
kb_meta(least_visited_state, 42).
kb_meta(least_state_visits, 1565).
kb_meta(states_never_visited, 0).

% state 1: visited 119069 times, northwest 14941 times with mean reward -0.7540
rule(rule_1, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s1)],
     robot(action, northwest), 0.4058).

% state 2: visited 99567 times, southeast 12457 times with mean reward 1.7830
rule(rule_2, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s2)],
     robot(action, southeast), 0.7229).

% state 3: visited 38378 times, east 4787 times with mean reward 1.8834
rule(rule_3, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s3)],
     robot(action, east), 0.7354).

% state 4: visited 5592 times, northeast 698 times with mean reward 1.9785
rule(rule_4, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s4)],
     robot(action, northeast), 0.7473).

% state 5: visited 3163 times, southeast 419 times with mean reward 1.8831
rule(rule_5, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s5)],
     robot(action, southeast), 0.7354).

% state 6: visited 5839 times, east 681 times with mean reward 1.9853
rule(rule_6, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s6)],
     robot(action, east), 0.7482).

% state 7: visited 42984 times, northeast 5340 times with mean reward 1.8893
rule(rule_7, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s7)],
     robot(action, northeast), 0.7362).

% state 8: visited 102196 times, north 12970 times with mean reward 1.8298
rule(rule_8, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s8)],
     robot(action, north), 0.7287).

% state 9: visited 42635 times, northwest 5358 times with mean reward 1.7867
rule(rule_9, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s1)],
     robot(action, northwest), 0.7233).

% state 10: visited 48658 times, southeast 6042 times with mean reward -0.7362
rule(rule_10, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s2)],
     robot(action, southeast), 0.4080).

% state 11: visited 42486 times, east 5364 times with mean reward 1.8134
rule(rule_11, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s3)],
     robot(action, east), 0.7267).

% state 12: visited 16784 times, northeast 2042 times with mean reward 1.8786
rule(rule_12, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s4)],
     robot(action, northeast), 0.7348).

% state 13: visited 3047 times, north 374 times with mean reward 2.0000
rule(rule_13, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s5)],
     robot(action, north), 0.7500).

% state 14: visited 1567 times, east 210 times with mean reward 1.9571
rule(rule_14, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s6)],
     robot(action, east), 0.7446).

% state 15: visited 2765 times, northeast 329 times with mean reward 2.0152
rule(rule_15, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s7)],
     robot(action, northeast), 0.7519).

% state 16: visited 18903 times, north 2375 times with mean reward 1.8939
rule(rule_16, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s8)],
     robot(action, north), 0.7367).

% state 17: visited 16565 times, northwest 2010 times with mean reward 1.9095
rule(rule_17, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s1)],
     robot(action, northwest), 0.7387).

% state 18: visited 43669 times, west 5455 times with mean reward 1.8266
rule(rule_18, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s2)],
     robot(action, west), 0.7283).

% state 19: visited 50555 times, east 6237 times with mean reward -0.7560
rule(rule_19, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s3)],
     robot(action, east), 0.4055).

% state 20: visited 43823 times, northeast 5401 times with mean reward 1.7897
rule(rule_20, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s4)],
     robot(action, northeast), 0.7237).

% state 21: visited 18868 times, north 2319 times with mean reward 1.8922
rule(rule_21, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s5)],
     robot(action, north), 0.7365).

% state 22: visited 2739 times, northwest 328 times with mean reward 2.0152
rule(rule_22, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s6)],
     robot(action, northwest), 0.7519).

% state 23: visited 1993 times, west 246 times with mean reward 1.9146
rule(rule_23, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s7)],
     robot(action, west), 0.7393).

% state 24: visited 2852 times, north 370 times with mean reward 1.9865
rule(rule_24, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s8)],
     robot(action, north), 0.7483).

% state 25: visited 5827 times, northwest 773 times with mean reward 1.9638
rule(rule_25, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s1)],
     robot(action, northwest), 0.7455).

% state 26: visited 37422 times, west 4724 times with mean reward 1.8893
rule(rule_26, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s2)],
     robot(action, west), 0.7362).

% state 27: visited 96743 times, southwest 12231 times with mean reward 1.8106
rule(rule_27, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s3)],
     robot(action, southwest), 0.7263).

% state 28: visited 125299 times, northeast 15608 times with mean reward -0.7645
rule(rule_28, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s4)],
     robot(action, northeast), 0.4044).

% state 29: visited 104639 times, north 13100 times with mean reward 1.8266
rule(rule_29, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s5)],
     robot(action, north), 0.7283).

% state 30: visited 42867 times, northwest 5401 times with mean reward 1.8780
rule(rule_30, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s6)],
     robot(action, northwest), 0.7347).

% state 31: visited 5581 times, west 711 times with mean reward 1.9789
rule(rule_31, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s7)],
     robot(action, west), 0.7474).

% state 32: visited 3119 times, north 404 times with mean reward 1.8639
rule(rule_32, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s8)],
     robot(action, north), 0.7330).

% state 33: visited 2642 times, northwest 327 times with mean reward 1.8899
rule(rule_33, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s1)],
     robot(action, northwest), 0.7362).

% state 34: visited 5687 times, west 694 times with mean reward 1.9726
rule(rule_34, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s2)],
     robot(action, west), 0.7466).

% state 35: visited 43305 times, southwest 5430 times with mean reward 1.8812
rule(rule_35, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s3)],
     robot(action, southwest), 0.7352).

% state 36: visited 103220 times, south 13018 times with mean reward 1.8306
rule(rule_36, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s4)],
     robot(action, south), 0.7288).

% state 37: visited 125860 times, southeast 15513 times with mean reward -0.7570
rule(rule_37, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s5)],
     robot(action, southeast), 0.4054).

% state 38: visited 99849 times, northwest 12440 times with mean reward 1.8052
rule(rule_38, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s6)],
     robot(action, northwest), 0.7257).

% state 39: visited 38988 times, west 4906 times with mean reward 1.8873
rule(rule_39, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s7)],
     robot(action, west), 0.7359).

% state 40: visited 5994 times, southwest 702 times with mean reward 1.9744
rule(rule_40, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s8)],
     robot(action, southwest), 0.7468).

% state 41: visited 2535 times, south 349 times with mean reward 1.9943
rule(rule_41, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s1)],
     robot(action, south), 0.7493).

% state 42: visited 1565 times, southeast 210 times with mean reward 1.7905
rule(rule_42, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s2)],
     robot(action, southeast), 0.7238).

% state 43: visited 3061 times, southwest 369 times with mean reward 2.0108
rule(rule_43, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s3)],
     robot(action, southwest), 0.7514).

% state 44: visited 17567 times, south 2201 times with mean reward 1.8819
rule(rule_44, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s4)],
     robot(action, south), 0.7352).

% state 45: visited 43303 times, southeast 5361 times with mean reward 1.7999
rule(rule_45, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s5)],
     robot(action, southeast), 0.7250).

% state 46: visited 50482 times, east 6338 times with mean reward -0.7466
rule(rule_46, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s6)],
     robot(action, east), 0.4067).

% state 47: visited 42855 times, west 5363 times with mean reward 1.8244
rule(rule_47, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s7)],
     robot(action, west), 0.7280).

% state 48: visited 16370 times, southwest 1988 times with mean reward 1.8924
rule(rule_48, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s8)],
     robot(action, southwest), 0.7365).

% state 49: visited 19060 times, south 2429 times with mean reward 1.8851
rule(rule_49, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s1)],
     robot(action, south), 0.7356).

% state 50: visited 3286 times, southeast 414 times with mean reward 2.0048
rule(rule_50, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s2)],
     robot(action, southeast), 0.7506).

% state 51: visited 1634 times, southwest 200 times with mean reward 1.8750
rule(rule_51, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s3)],
     robot(action, southwest), 0.7344).

% state 52: visited 2664 times, south 315 times with mean reward 1.9619
rule(rule_52, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s4)],
     robot(action, south), 0.7452).

% state 53: visited 15563 times, southeast 1992 times with mean reward 1.8981
rule(rule_53, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s5)],
     robot(action, southeast), 0.7373).

% state 54: visited 38522 times, east 4737 times with mean reward 1.8166
rule(rule_54, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s6)],
     robot(action, east), 0.7271).

% state 55: visited 47398 times, west 5875 times with mean reward -0.7481
rule(rule_55, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s7)],
     robot(action, west), 0.4065).

% state 56: visited 41366 times, southwest 5248 times with mean reward 1.7675
rule(rule_56, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s8)],
     robot(action, southwest), 0.7209).

% state 57: visited 103568 times, south 13147 times with mean reward 1.8189
rule(rule_57, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s1)],
     robot(action, south), 0.7274).

% state 58: visited 43708 times, southeast 5513 times with mean reward 1.8865
rule(rule_58, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s2)],
     robot(action, southeast), 0.7358).

% state 59: visited 6090 times, east 746 times with mean reward 1.9678
rule(rule_59, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s3)],
     robot(action, east), 0.7460).

% state 60: visited 3157 times, south 379 times with mean reward 1.8892
rule(rule_60, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s4)],
     robot(action, south), 0.7361).

% state 61: visited 5365 times, southeast 720 times with mean reward 1.9819
rule(rule_61, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s5)],
     robot(action, southeast), 0.7477).

% state 62: visited 37982 times, east 4787 times with mean reward 1.8864
rule(rule_62, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s6)],
     robot(action, east), 0.7358).

% state 63: visited 100286 times, northeast 12679 times with mean reward 1.8090
rule(rule_63, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s7)],
     robot(action, northeast), 0.7261).

% state 64: visited 126849 times, southwest 16065 times with mean reward -0.7557
rule(rule_64, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s8)],
     robot(action, southwest), 0.4055).

% safe zone: 24973266 moves towards the target, mean reward 0.0622
rule(rule_65, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.5078).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_66, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_67, [robot(zone, collision)],
     robot(action, stop), 1.0000).
