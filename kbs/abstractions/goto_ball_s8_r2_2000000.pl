% qlkb knowledge base: task goto_ball, 2000000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 2000000 --seed 1 --epsilon 0.5 --sectors 8 --rings 2 --train-obstacles 8 --train-moving 4 --train-speed-max 0.45 --out FILE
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
%   sectors          8           sectors of the goal's and obstacles' directions: 4 quadrants (the paper) or 8 sectors of 45 degrees
%   rings            2           equal distance rings of the closest obstacle inside the not-safe band, 1..3 (1: the paper, no ring condition)
%   train_obstacles  8           obstacles in each training episode, 1..32
%   train_moving     4           how many of the training obstacles move (straight, bouncing off the walls)
%   train_speed_max  0.45        fastest moving training obstacle (m/s)
%   episodes         2000000     training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 1720625 victories, 273317 collisions, 6058 timeouts;
% 39456899 not-safe moves (learned), 92034773 safe moves.
%
% Abstraction: 8 sectors, 2 rings (near, far): 128 not-safe states.
% Least-visited state: 83, 16021 updates; 0 states never visited.
% Rules: 128 not-safe states merged into 104 rules that decide exactly
% as the per-state table (each state is matched by exactly one rule), plus the 3 zone
% rules: 131 rules before merging, 107 after. A merged rule's CF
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
kb_meta(epsilon, 0.5).
kb_meta(max_steps, 600).
kb_meta(sectors, 8).
kb_meta(rings, 2).
kb_meta(train_obstacles, 8).
kb_meta(train_moving, 4).
kb_meta(train_speed_max, 0.45).
kb_meta(episodes, 2000000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 1720625).
kb_meta(training_collisions, 273317).
kb_meta(training_timeouts, 6058).
kb_meta(states, 128).
kb_meta(rules_before_merging, 131).
kb_meta(rules_after_merging, 107).
kb_meta(least_visited_state, 83).
kb_meta(least_state_visits, 16021).
kb_meta(states_never_visited, 0).

% state 1: visited 254839 times, northwest 143330 times with mean reward -1.2082
rule(rule_1, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s1), obstacle(ring, near)],
     robot(action, northwest), 0.3490).

% state 2: visited 2004646 times, south 1127265 times with mean reward -0.4828
rule(rule_2, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s1), obstacle(ring, far)],
     robot(action, south), 0.4397).

% 2 states (3, 4): visited 1937560 times, southeast 1089905 times with mean reward 0.8126
rule(rule_3, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s2)],
     robot(action, southeast), 0.6016).

% state 5: visited 138988 times, southeast 78137 times with mean reward 1.4490
rule(rule_4, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s3), obstacle(ring, near)],
     robot(action, southeast), 0.6811).

% state 6: visited 673959 times, east 379250 times with mean reward 1.2017
rule(rule_5, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s3), obstacle(ring, far)],
     robot(action, east), 0.6502).

% state 7: visited 61288 times, east 33693 times with mean reward 1.5797
rule(rule_6, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s4), obstacle(ring, near)],
     robot(action, east), 0.6975).

% state 8: visited 178140 times, northeast 100579 times with mean reward 0.9880
rule(rule_7, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s4), obstacle(ring, far)],
     robot(action, northeast), 0.6235).

% state 9: visited 42386 times, northeast 20223 times with mean reward 1.5769
rule(rule_8, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s5), obstacle(ring, near)],
     robot(action, northeast), 0.6971).

% state 10: visited 115827 times, southeast 64658 times with mean reward 1.0159
rule(rule_9, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s5), obstacle(ring, far)],
     robot(action, southeast), 0.6270).

% state 11: visited 63224 times, north 24022 times with mean reward 1.4576
rule(rule_10, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s6), obstacle(ring, near)],
     robot(action, north), 0.6822).

% state 12: visited 174079 times, east 96224 times with mean reward 0.7697
rule(rule_11, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s6), obstacle(ring, far)],
     robot(action, east), 0.5962).

% state 13: visited 128701 times, north 72321 times with mean reward 1.4372
rule(rule_12, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s7), obstacle(ring, near)],
     robot(action, north), 0.6796).

% state 14: visited 554527 times, northeast 311956 times with mean reward 0.9855
rule(rule_13, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s7), obstacle(ring, far)],
     robot(action, northeast), 0.6232).

% 2 states (15, 16): visited 1186057 times, north 667543 times with mean reward 0.8189
rule(rule_14, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s8)],
     robot(action, north), 0.6024).

% 2 states (17, 18): visited 876475 times, northwest 493455 times with mean reward 0.7115
rule(rule_15, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s1)],
     robot(action, northwest), 0.5889).

% 2 states (19, 20): visited 1393858 times, west 782865 times with mean reward -0.4876
rule(rule_16, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s2)],
     robot(action, west), 0.4390).

% 2 states (21, 22): visited 449977 times, east 252675 times with mean reward 1.0774
rule(rule_17, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s3)],
     robot(action, east), 0.6347).

% state 23: visited 62060 times, east 34833 times with mean reward 1.4948
rule(rule_18, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s4), obstacle(ring, near)],
     robot(action, east), 0.6868).

% state 24: visited 241478 times, northeast 136640 times with mean reward 1.0977
rule(rule_19, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s4), obstacle(ring, far)],
     robot(action, northeast), 0.6372).

% state 25: visited 33955 times, east 18959 times with mean reward 1.5608
rule(rule_20, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s5), obstacle(ring, near)],
     robot(action, east), 0.6951).

% state 26: visited 85486 times, north 47763 times with mean reward 0.8426
rule(rule_21, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s5), obstacle(ring, far)],
     robot(action, north), 0.6053).

% state 27: visited 22441 times, northeast 9452 times with mean reward 1.6155
rule(rule_22, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s6), obstacle(ring, near)],
     robot(action, northeast), 0.7019).

% state 28: visited 57686 times, northwest 31218 times with mean reward 0.8567
rule(rule_23, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s6), obstacle(ring, far)],
     robot(action, northwest), 0.6071).

% state 29: visited 27751 times, north 15476 times with mean reward 1.6330
rule(rule_24, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s7), obstacle(ring, near)],
     robot(action, north), 0.7041).

% state 30: visited 80757 times, northeast 44229 times with mean reward 0.8751
rule(rule_25, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s7), obstacle(ring, far)],
     robot(action, northeast), 0.6094).

% state 31: visited 55971 times, northwest 31332 times with mean reward 1.4123
rule(rule_26, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s8), obstacle(ring, near)],
     robot(action, northwest), 0.6765).

% state 32: visited 262832 times, north 147379 times with mean reward 1.1695
rule(rule_27, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s8), obstacle(ring, far)],
     robot(action, north), 0.6462).

% state 33: visited 52143 times, west 29409 times with mean reward 1.5003
rule(rule_28, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s1), obstacle(ring, near)],
     robot(action, west), 0.6875).

% state 34: visited 202270 times, northwest 112344 times with mean reward 1.0833
rule(rule_29, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s1), obstacle(ring, far)],
     robot(action, northwest), 0.6354).

% 2 states (35, 36): visited 336813 times, west 189618 times with mean reward 1.0270
rule(rule_30, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s2)],
     robot(action, west), 0.6284).

% 2 states (37, 38): visited 586061 times, east 325372 times with mean reward -0.5692
rule(rule_31, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s3)],
     robot(action, east), 0.4288).

% 2 states (39, 40): visited 485448 times, northeast 272593 times with mean reward 1.0254
rule(rule_32, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s4)],
     robot(action, northeast), 0.6282).

% state 41: visited 50367 times, northeast 28287 times with mean reward 1.5149
rule(rule_33, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s5), obstacle(ring, near)],
     robot(action, northeast), 0.6894).

% state 42: visited 249583 times, north 140440 times with mean reward 1.2300
rule(rule_34, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s5), obstacle(ring, far)],
     robot(action, north), 0.6537).

% state 43: visited 22776 times, north 11334 times with mean reward 1.7579
rule(rule_35, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s6), obstacle(ring, near)],
     robot(action, north), 0.7197).

% state 44: visited 64532 times, northwest 36059 times with mean reward 1.0829
rule(rule_36, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s6), obstacle(ring, far)],
     robot(action, northwest), 0.6354).

% state 45: visited 16416 times, north 8917 times with mean reward 1.7861
rule(rule_37, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s7), obstacle(ring, near)],
     robot(action, north), 0.7233).

% state 46: visited 47844 times, west 22051 times with mean reward 1.1395
rule(rule_38, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s7), obstacle(ring, far)],
     robot(action, west), 0.6424).

% state 47: visited 25294 times, west 13040 times with mean reward 1.4982
rule(rule_39, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s8), obstacle(ring, near)],
     robot(action, west), 0.6873).

% state 48: visited 66988 times, north 37353 times with mean reward 1.0446
rule(rule_40, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s8), obstacle(ring, far)],
     robot(action, north), 0.6306).

% state 49: visited 73658 times, southwest 41108 times with mean reward 1.4460
rule(rule_41, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s1), obstacle(ring, near)],
     robot(action, southwest), 0.6808).

% state 50: visited 176234 times, northwest 97704 times with mean reward 0.7348
rule(rule_42, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s1), obstacle(ring, far)],
     robot(action, northwest), 0.5919).

% state 51: visited 141441 times, southwest 79633 times with mean reward 1.4117
rule(rule_43, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s2), obstacle(ring, near)],
     robot(action, southwest), 0.6765).

% state 52: visited 534544 times, west 298394 times with mean reward 0.9774
rule(rule_44, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s2), obstacle(ring, far)],
     robot(action, west), 0.6222).

% 2 states (53, 54): visited 1015719 times, southwest 571191 times with mean reward 0.8484
rule(rule_45, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s3)],
     robot(action, southwest), 0.6060).

% 2 states (55, 56): visited 2756187 times, northeast 1540666 times with mean reward -0.4693
rule(rule_46, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s4)],
     robot(action, northeast), 0.4413).

% 2 states (57, 58): visited 2192216 times, north 1232221 times with mean reward 0.7649
rule(rule_47, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s5)],
     robot(action, north), 0.5956).

% state 59: visited 124970 times, north 70627 times with mean reward 1.4427
rule(rule_48, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s6), obstacle(ring, near)],
     robot(action, north), 0.6803).

% state 60: visited 656562 times, northwest 369099 times with mean reward 1.1669
rule(rule_49, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s6), obstacle(ring, far)],
     robot(action, northwest), 0.6459).

% state 61: visited 61329 times, northwest 29270 times with mean reward 1.6094
rule(rule_50, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s7), obstacle(ring, near)],
     robot(action, northwest), 0.7012).

% state 62: visited 173752 times, west 96838 times with mean reward 0.8164
rule(rule_51, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s7), obstacle(ring, far)],
     robot(action, west), 0.6021).

% state 63: visited 40479 times, northwest 21509 times with mean reward 1.5750
rule(rule_52, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s8), obstacle(ring, near)],
     robot(action, northwest), 0.6969).

% state 64: visited 106258 times, north 59789 times with mean reward 1.0304
rule(rule_53, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s8), obstacle(ring, far)],
     robot(action, north), 0.6288).

% state 65: visited 38041 times, southwest 17637 times with mean reward 1.5513
rule(rule_54, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s1), obstacle(ring, near)],
     robot(action, southwest), 0.6939).

% state 66: visited 91608 times, south 45975 times with mean reward 0.8296
rule(rule_55, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s1), obstacle(ring, far)],
     robot(action, south), 0.6037).

% state 67: visited 62355 times, southwest 15672 times with mean reward 1.5962
rule(rule_56, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s2), obstacle(ring, near)],
     robot(action, southwest), 0.6995).

% state 68: visited 179333 times, west 99423 times with mean reward 0.8108
rule(rule_57, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s2), obstacle(ring, far)],
     robot(action, west), 0.6014).

% state 69: visited 128368 times, south 71996 times with mean reward 1.4492
rule(rule_58, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s3), obstacle(ring, near)],
     robot(action, south), 0.6812).

% state 70: visited 669714 times, southwest 377052 times with mean reward 1.1753
rule(rule_59, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s3), obstacle(ring, far)],
     robot(action, southwest), 0.6469).

% 2 states (71, 72): visited 2218696 times, south 1249221 times with mean reward 0.7698
rule(rule_60, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s4)],
     robot(action, south), 0.5962).

% 2 states (73, 74): visited 2780914 times, southeast 1560234 times with mean reward -0.4789
rule(rule_61, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s5)],
     robot(action, southeast), 0.4401).

% 2 states (75, 76): visited 1021697 times, northwest 574174 times with mean reward 0.8403
rule(rule_62, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s6)],
     robot(action, northwest), 0.6050).

% state 77: visited 140820 times, northwest 79290 times with mean reward 1.3962
rule(rule_63, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s7), obstacle(ring, near)],
     robot(action, northwest), 0.6745).

% state 78: visited 537829 times, west 300030 times with mean reward 0.9714
rule(rule_64, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s7), obstacle(ring, far)],
     robot(action, west), 0.6214).

% 2 states (79, 80): visited 223805 times, northwest 125954 times with mean reward 1.0664
rule(rule_65, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s8)],
     robot(action, northwest), 0.6333).

% state 81: visited 22896 times, southwest 8283 times with mean reward 1.5341
rule(rule_66, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s1), obstacle(ring, near)],
     robot(action, southwest), 0.6918).

% state 82: visited 57919 times, west 32624 times with mean reward 1.0798
rule(rule_67, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s1), obstacle(ring, far)],
     robot(action, west), 0.6350).

% state 83: visited 16021 times, southwest 8860 times with mean reward 1.7239
rule(rule_68, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s2), obstacle(ring, near)],
     robot(action, southwest), 0.7155).

% state 84: visited 41683 times, southeast 5911 times with mean reward 1.1199
rule(rule_69, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s2), obstacle(ring, far)],
     robot(action, southeast), 0.6400).

% state 85: visited 23765 times, south 11994 times with mean reward 1.7420
rule(rule_70, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s3), obstacle(ring, near)],
     robot(action, south), 0.7177).

% state 86: visited 72148 times, southwest 40033 times with mean reward 1.1162
rule(rule_71, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s3), obstacle(ring, far)],
     robot(action, southwest), 0.6395).

% state 87: visited 53361 times, southeast 29926 times with mean reward 1.4978
rule(rule_72, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s4), obstacle(ring, near)],
     robot(action, southeast), 0.6872).

% state 88: visited 269292 times, south 151435 times with mean reward 1.2494
rule(rule_73, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s4), obstacle(ring, far)],
     robot(action, south), 0.6562).

% 2 states (89, 90): visited 529493 times, southeast 298657 times with mean reward 1.0257
rule(rule_74, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s5)],
     robot(action, southeast), 0.6282).

% 2 states (91, 92): visited 635320 times, east 351712 times with mean reward -0.5746
rule(rule_75, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s6)],
     robot(action, east), 0.4282).

% 2 states (93, 94): visited 357701 times, west 200924 times with mean reward 0.9784
rule(rule_76, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s7)],
     robot(action, west), 0.6223).

% state 95: visited 54347 times, west 30741 times with mean reward 1.4944
rule(rule_77, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s8), obstacle(ring, near)],
     robot(action, west), 0.6868).

% state 96: visited 214936 times, southwest 120462 times with mean reward 1.0480
rule(rule_78, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s8), obstacle(ring, far)],
     robot(action, southwest), 0.6310).

% state 97: visited 52508 times, southwest 29741 times with mean reward 1.4583
rule(rule_79, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s1), obstacle(ring, near)],
     robot(action, southwest), 0.6823).

% state 98: visited 242587 times, south 134273 times with mean reward 1.1064
rule(rule_80, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s1), obstacle(ring, far)],
     robot(action, south), 0.6383).

% state 99: visited 27716 times, southwest 12776 times with mean reward 1.5204
rule(rule_81, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s2), obstacle(ring, near)],
     robot(action, southwest), 0.6900).

% state 100: visited 73769 times, southeast 41620 times with mean reward 0.9627
rule(rule_82, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s2), obstacle(ring, far)],
     robot(action, southeast), 0.6203).

% state 101: visited 18539 times, southeast 7213 times with mean reward 1.7456
rule(rule_83, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s3), obstacle(ring, near)],
     robot(action, southeast), 0.7182).

% state 102: visited 53572 times, east 29828 times with mean reward 1.1314
rule(rule_84, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s3), obstacle(ring, far)],
     robot(action, east), 0.6414).

% state 103: visited 25450 times, southeast 14018 times with mean reward 1.7002
rule(rule_85, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s4), obstacle(ring, near)],
     robot(action, southeast), 0.7125).

% state 104: visited 74970 times, south 41807 times with mean reward 1.0377
rule(rule_86, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s4), obstacle(ring, far)],
     robot(action, south), 0.6297).

% state 105: visited 53260 times, east 29881 times with mean reward 1.5514
rule(rule_87, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s5), obstacle(ring, near)],
     robot(action, east), 0.6939).

% state 106: visited 244690 times, southeast 137818 times with mean reward 1.1251
rule(rule_88, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s5), obstacle(ring, far)],
     robot(action, southeast), 0.6406).

% 2 states (107, 108): visited 472340 times, east 265527 times with mean reward 1.0609
rule(rule_89, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s6)],
     robot(action, east), 0.6326).

% state 109: visited 67526 times, northeast 37482 times with mean reward -1.3016
rule(rule_90, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s7), obstacle(ring, near)],
     robot(action, northeast), 0.3373).

% state 110: visited 831911 times, northwest 195245 times with mean reward 0.3249
rule(rule_91, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s7), obstacle(ring, far)],
     robot(action, northwest), 0.5406).

% 2 states (111, 112): visited 388027 times, southwest 218403 times with mean reward 1.0052
rule(rule_92, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s8)],
     robot(action, southwest), 0.6257).

% 2 states (113, 114): visited 1172837 times, south 659042 times with mean reward 1.0389
rule(rule_93, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s1)],
     robot(action, south), 0.6299).

% state 115: visited 111093 times, south 62239 times with mean reward 1.5336
rule(rule_94, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s2), obstacle(ring, near)],
     robot(action, south), 0.6917).

% state 116: visited 611205 times, southeast 343094 times with mean reward 1.2067
rule(rule_95, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s2), obstacle(ring, far)],
     robot(action, southeast), 0.6508).

% state 117: visited 49368 times, southeast 27738 times with mean reward 1.7271
rule(rule_96, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s3), obstacle(ring, near)],
     robot(action, southeast), 0.7159).

% state 118: visited 152945 times, east 83887 times with mean reward 1.0446
rule(rule_97, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s3), obstacle(ring, far)],
     robot(action, east), 0.6306).

% state 119: visited 35715 times, southeast 19866 times with mean reward 1.7276
rule(rule_98, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s4), obstacle(ring, near)],
     robot(action, southeast), 0.7159).

% state 120: visited 99135 times, south 41930 times with mean reward 1.0811
rule(rule_99, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s4), obstacle(ring, far)],
     robot(action, south), 0.6351).

% state 121: visited 43958 times, east 23476 times with mean reward 1.5460
rule(rule_100, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s5), obstacle(ring, near)],
     robot(action, east), 0.6933).

% state 122: visited 103996 times, southeast 57279 times with mean reward 0.8197
rule(rule_101, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s5), obstacle(ring, far)],
     robot(action, southeast), 0.6025).

% 2 states (123, 124): visited 516965 times, northeast 290720 times with mean reward 1.1634
rule(rule_102, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s6)],
     robot(action, northeast), 0.6454).

% 2 states (125, 126): visited 729835 times, northeast 410810 times with mean reward 0.9018
rule(rule_103, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s7)],
     robot(action, northeast), 0.6127).

% 2 states (127, 128): visited 1334979 times, southwest 750487 times with mean reward -0.5499
rule(rule_104, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s8)],
     robot(action, southwest), 0.4313).

% safe zone: 92034773 moves towards the target, mean reward -0.0183
rule(rule_105, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.4977).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_106, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_107, [robot(zone, collision)],
     robot(action, stop), 1.0000).
