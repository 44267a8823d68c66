% qlkb knowledge base: task goto_ball, 3000000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 3000000 --seed 1 --sectors 8 --rings 2 --motion --train-obstacles 8 --train-moving 4 --train-speed-max 0.45 --out FILE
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
%   rings            2           equal distance rings of the closest obstacle inside the not-safe band, 1..3 (1: the paper, no ring condition)
%   motion           True        the state tells whether the closest obstacle is approaching, receding or static
%   train_obstacles  8           obstacles in each training episode, 1..32
%   train_moving     4           how many of the training obstacles move (straight, bouncing off the walls)
%   train_speed_max  0.45        fastest moving training obstacle (m/s)
%   episodes         3000000     training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 1792800 victories, 1207196 collisions, 4 timeouts;
% 57200912 not-safe moves (learned), 110158078 safe moves.
%
% Abstraction: 8 sectors, 2 rings (near, far), motion (approaching, receding, static): 384 not-safe states.
% Least-visited state: 82, 6379 updates; 0 states never visited.
% Rules: 384 not-safe states merged into 195 rules that decide exactly
% as the per-state table (each state is matched by exactly one rule), plus the 3 zone
% rules: 387 rules before merging, 198 after. A merged rule's CF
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
kb_meta(rings, 2).
kb_meta(motion, true).
kb_meta(train_obstacles, 8).
kb_meta(train_moving, 4).
kb_meta(train_speed_max, 0.45).
kb_meta(episodes, 3000000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 1792800).
kb_meta(training_collisions, 1207196).
kb_meta(training_timeouts, 4).
kb_meta(states, 384).
kb_meta(rules_before_merging, 387).
kb_meta(rules_after_merging, 198).
kb_meta(least_visited_state, 82).
kb_meta(least_state_visits, 6379).
kb_meta(states_never_visited, 0).

% state 1: visited 130887 times, northwest 16536 times with mean reward -1.4505
rule(rule_1, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s1), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, northwest), 0.3187).

% state 4: visited 194382 times, southwest 24383 times with mean reward -0.6103
rule(rule_2, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s1), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, southwest), 0.4237).

% state 2: visited 39758 times, north 4890 times with mean reward -0.7658
rule(rule_3, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s1), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, north), 0.4043).

% state 5: visited 388856 times, west 48474 times with mean reward 0.5296
rule(rule_4, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s1), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, west), 0.5662).

% 2 states (3, 6): visited 2069486 times, northwest 258288 times with mean reward -0.7704
rule(rule_5, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s1), obstacle(motion, static)],
     robot(action, northwest), 0.4037).

% 6 states (7, 8, 9, 10, 11, 12): visited 2206183 times, southeast 276159 times with mean reward 1.4701
rule(rule_6, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s2)],
     robot(action, southeast), 0.6838).

% 2 states (13, 16): visited 145705 times, southeast 18400 times with mean reward 1.6325
rule(rule_7, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s3), obstacle(motion, approaching)],
     robot(action, southeast), 0.7041).

% 2 states (14, 17): visited 99460 times, east 12351 times with mean reward 1.6386
rule(rule_8, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s3), obstacle(motion, receding)],
     robot(action, east), 0.7048).

% 2 states (15, 18): visited 653733 times, east 81470 times with mean reward 1.7934
rule(rule_9, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s3), obstacle(motion, static)],
     robot(action, east), 0.7242).

% 2 states (19, 22): visited 54203 times, southeast 6771 times with mean reward 1.6046
rule(rule_10, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s4), obstacle(motion, approaching)],
     robot(action, southeast), 0.7006).

% 2 states (20, 23): visited 49127 times, northeast 6077 times with mean reward 1.6766
rule(rule_11, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s4), obstacle(motion, receding)],
     robot(action, northeast), 0.7096).

% 2 states (21, 24): visited 133569 times, northeast 16853 times with mean reward 1.8131
rule(rule_12, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s4), obstacle(motion, static)],
     robot(action, northeast), 0.7266).

% 2 states (25, 28): visited 33651 times, northeast 4270 times with mean reward 1.5208
rule(rule_13, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s5), obstacle(motion, approaching)],
     robot(action, northeast), 0.6901).

% 2 states (26, 29): visited 41771 times, north 5216 times with mean reward 1.6806
rule(rule_14, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s5), obstacle(motion, receding)],
     robot(action, north), 0.7101).

% state 27: visited 41238 times, southeast 5126 times with mean reward 1.8654
rule(rule_15, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s5), obstacle(ring, near), obstacle(motion, static)],
     robot(action, southeast), 0.7332).

% state 30: visited 43317 times, north 5391 times with mean reward 1.6845
rule(rule_16, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s5), obstacle(ring, far), obstacle(motion, static)],
     robot(action, north), 0.7106).

% 2 states (31, 34): visited 55600 times, north 6979 times with mean reward 1.5726
rule(rule_17, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s6), obstacle(motion, approaching)],
     robot(action, north), 0.6966).

% 2 states (32, 35): visited 49720 times, east 6281 times with mean reward 1.7115
rule(rule_18, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s6), obstacle(motion, receding)],
     robot(action, east), 0.7139).

% 2 states (33, 36): visited 138346 times, east 17208 times with mean reward 1.8180
rule(rule_19, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s6), obstacle(motion, static)],
     robot(action, east), 0.7273).

% 2 states (37, 40): visited 154688 times, north 19138 times with mean reward 1.6359
rule(rule_20, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s7), obstacle(motion, approaching)],
     robot(action, north), 0.7045).

% 2 states (38, 41): visited 103345 times, northeast 12987 times with mean reward 1.6341
rule(rule_21, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s7), obstacle(motion, receding)],
     robot(action, northeast), 0.7043).

% 2 states (39, 42): visited 712055 times, northeast 89133 times with mean reward 1.7935
rule(rule_22, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s7), obstacle(motion, static)],
     robot(action, northeast), 0.7242).

% 6 states (43, 44, 45, 46, 47, 48): visited 2284225 times, north 285957 times with mean reward 1.4934
rule(rule_23, [robot(zone, not_safe), target(sector, s1), obstacle(sector, s8)],
     robot(action, north), 0.6867).

% 6 states (49, 50, 51, 52, 53, 54): visited 1042128 times, northwest 130166 times with mean reward 1.4821
rule(rule_24, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s1)],
     robot(action, northwest), 0.6853).

% state 55: visited 59486 times, west 7429 times with mean reward -1.4517
rule(rule_25, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s2), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, west), 0.3185).

% state 56: visited 18090 times, east 2306 times with mean reward -0.6353
rule(rule_26, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s2), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, east), 0.4206).

% state 57: visited 238930 times, west 29942 times with mean reward -1.0082
rule(rule_27, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s2), obstacle(ring, near), obstacle(motion, static)],
     robot(action, west), 0.3740).

% state 58: visited 88518 times, southwest 11028 times with mean reward -0.6217
rule(rule_28, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s2), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, southwest), 0.4223).

% state 59: visited 173877 times, south 21922 times with mean reward 0.5198
rule(rule_29, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s2), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, south), 0.5650).

% state 60: visited 660708 times, southeast 82517 times with mean reward -0.6799
rule(rule_30, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s2), obstacle(ring, far), obstacle(motion, static)],
     robot(action, southeast), 0.4150).

% 6 states (61, 62, 63, 64, 65, 66): visited 996847 times, east 124649 times with mean reward 1.4973
rule(rule_31, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s3)],
     robot(action, east), 0.6872).

% 2 states (67, 70): visited 67134 times, east 8538 times with mean reward 1.6097
rule(rule_32, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s4), obstacle(motion, approaching)],
     robot(action, east), 0.7012).

% 2 states (68, 71): visited 46160 times, northeast 5781 times with mean reward 1.6611
rule(rule_33, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s4), obstacle(motion, receding)],
     robot(action, northeast), 0.7076).

% 2 states (69, 72): visited 301817 times, northeast 37565 times with mean reward 1.8186
rule(rule_34, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s4), obstacle(motion, static)],
     robot(action, northeast), 0.7273).

% state 73: visited 14385 times, northeast 1780 times with mean reward 1.7888
rule(rule_35, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s5), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, northeast), 0.7236).

% state 76: visited 11905 times, east 1509 times with mean reward 1.3757
rule(rule_36, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s5), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, east), 0.6720).

% 2 states (74, 77): visited 24676 times, north 3109 times with mean reward 1.7514
rule(rule_37, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s5), obstacle(motion, receding)],
     robot(action, north), 0.7189).

% 2 states (75, 78): visited 68367 times, north 8366 times with mean reward 1.8372
rule(rule_38, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s5), obstacle(motion, static)],
     robot(action, north), 0.7296).

% state 79: visited 9319 times, northeast 1168 times with mean reward 1.7997
rule(rule_39, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s6), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, northeast), 0.7250).

% state 82: visited 6379 times, north 747 times with mean reward 1.3146
rule(rule_40, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s6), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, north), 0.6643).

% 2 states (80, 83): visited 20061 times, east 2554 times with mean reward 1.6504
rule(rule_41, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s6), obstacle(motion, receding)],
     robot(action, east), 0.7063).

% state 81: visited 22671 times, northwest 2821 times with mean reward 1.8189
rule(rule_42, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s6), obstacle(ring, near), obstacle(motion, static)],
     robot(action, northwest), 0.7274).

% state 84: visited 22755 times, east 2899 times with mean reward 1.6961
rule(rule_43, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s6), obstacle(ring, far), obstacle(motion, static)],
     robot(action, east), 0.7120).

% state 85: visited 14847 times, north 1872 times with mean reward 1.7687
rule(rule_44, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s7), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, north), 0.7211).

% state 88: visited 12328 times, northwest 1539 times with mean reward 1.3678
rule(rule_45, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s7), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, northwest), 0.6710).

% 2 states (86, 89): visited 25504 times, northeast 3225 times with mean reward 1.7296
rule(rule_46, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s7), obstacle(motion, receding)],
     robot(action, northeast), 0.7162).

% 2 states (87, 90): visited 71584 times, northeast 8918 times with mean reward 1.8324
rule(rule_47, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s7), obstacle(motion, static)],
     robot(action, northeast), 0.7290).

% 2 states (91, 94): visited 75040 times, northwest 9432 times with mean reward 1.6031
rule(rule_48, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s8), obstacle(motion, approaching)],
     robot(action, northwest), 0.7004).

% 2 states (92, 95): visited 53032 times, north 6753 times with mean reward 1.6348
rule(rule_49, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s8), obstacle(motion, receding)],
     robot(action, north), 0.7044).

% 2 states (93, 96): visited 343165 times, north 42958 times with mean reward 1.8064
rule(rule_50, [robot(zone, not_safe), target(sector, s2), obstacle(sector, s8), obstacle(motion, static)],
     robot(action, north), 0.7258).

% 2 states (97, 100): visited 68034 times, west 8538 times with mean reward 1.6015
rule(rule_51, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s1), obstacle(motion, approaching)],
     robot(action, west), 0.7002).

% 2 states (98, 101): visited 47023 times, northwest 5794 times with mean reward 1.6572
rule(rule_52, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s1), obstacle(motion, receding)],
     robot(action, northwest), 0.7072).

% 2 states (99, 102): visited 303123 times, northwest 37957 times with mean reward 1.8106
rule(rule_53, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s1), obstacle(motion, static)],
     robot(action, northwest), 0.7263).

% 6 states (103, 104, 105, 106, 107, 108): visited 1001314 times, west 125250 times with mean reward 1.4925
rule(rule_54, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s2)],
     robot(action, west), 0.6866).

% state 109: visited 60540 times, east 7590 times with mean reward -1.4493
rule(rule_55, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s3), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, east), 0.3188).

% state 112: visited 89154 times, southeast 11110 times with mean reward -0.6020
rule(rule_56, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s3), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, southeast), 0.4248).

% state 110: visited 17880 times, west 2171 times with mean reward -0.6278
rule(rule_57, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s3), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, west), 0.4215).

% state 113: visited 174185 times, southeast 21758 times with mean reward 0.5178
rule(rule_58, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s3), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, southeast), 0.5647).

% 2 states (111, 114): visited 909035 times, east 114204 times with mean reward -0.7680
rule(rule_59, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s3), obstacle(motion, static)],
     robot(action, east), 0.4040).

% 6 states (115, 116, 117, 118, 119, 120): visited 1031939 times, northeast 129199 times with mean reward 1.4642
rule(rule_60, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s4)],
     robot(action, northeast), 0.6830).

% 2 states (121, 124): visited 74006 times, northeast 9225 times with mean reward 1.5950
rule(rule_61, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s5), obstacle(motion, approaching)],
     robot(action, northeast), 0.6994).

% 2 states (122, 125): visited 54379 times, north 6899 times with mean reward 1.6549
rule(rule_62, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s5), obstacle(motion, receding)],
     robot(action, north), 0.7069).

% 2 states (123, 126): visited 338102 times, north 42248 times with mean reward 1.8075
rule(rule_63, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s5), obstacle(motion, static)],
     robot(action, north), 0.7259).

% 2 states (127, 130): visited 26179 times, north 3229 times with mean reward 1.5813
rule(rule_64, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s6), obstacle(motion, approaching)],
     robot(action, north), 0.6977).

% 2 states (128, 131): visited 24715 times, northwest 3159 times with mean reward 1.7214
rule(rule_65, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s6), obstacle(motion, receding)],
     robot(action, northwest), 0.7152).

% 2 states (129, 132): visited 71469 times, northwest 8760 times with mean reward 1.8533
rule(rule_66, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s6), obstacle(motion, static)],
     robot(action, northwest), 0.7317).

% 2 states (133, 136): visited 16273 times, north 1927 times with mean reward 1.5163
rule(rule_67, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s7), obstacle(motion, approaching)],
     robot(action, north), 0.6895).

% state 134: visited 7362 times, northeast 948 times with mean reward 1.8470
rule(rule_68, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s7), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, northeast), 0.7309).

% state 137: visited 12713 times, west 1577 times with mean reward 1.5130
rule(rule_69, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s7), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, west), 0.6891).

% state 135: visited 23068 times, northeast 2885 times with mean reward 1.8340
rule(rule_70, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s7), obstacle(ring, near), obstacle(motion, static)],
     robot(action, northeast), 0.7292).

% state 138: visited 22897 times, west 2837 times with mean reward 1.6782
rule(rule_71, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s7), obstacle(ring, far), obstacle(motion, static)],
     robot(action, west), 0.7098).

% 2 states (139, 142): visited 25918 times, northwest 3226 times with mean reward 1.5911
rule(rule_72, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s8), obstacle(motion, approaching)],
     robot(action, northwest), 0.6989).

% 2 states (140, 143): visited 25041 times, north 3077 times with mean reward 1.7455
rule(rule_73, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s8), obstacle(motion, receding)],
     robot(action, north), 0.7182).

% 2 states (141, 144): visited 69791 times, north 8671 times with mean reward 1.8585
rule(rule_74, [robot(zone, not_safe), target(sector, s3), obstacle(sector, s8), obstacle(motion, static)],
     robot(action, north), 0.7323).

% 2 states (145, 148): visited 53221 times, southwest 6630 times with mean reward 1.5973
rule(rule_75, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s1), obstacle(motion, approaching)],
     robot(action, southwest), 0.6997).

% 2 states (146, 149): visited 48557 times, northwest 6023 times with mean reward 1.7043
rule(rule_76, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s1), obstacle(motion, receding)],
     robot(action, northwest), 0.7130).

% 2 states (147, 150): visited 132264 times, northwest 16440 times with mean reward 1.8041
rule(rule_77, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s1), obstacle(motion, static)],
     robot(action, northwest), 0.7255).

% 2 states (151, 154): visited 146670 times, southwest 18667 times with mean reward 1.6152
rule(rule_78, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s2), obstacle(motion, approaching)],
     robot(action, southwest), 0.7019).

% 2 states (152, 155): visited 98442 times, west 12197 times with mean reward 1.6381
rule(rule_79, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s2), obstacle(motion, receding)],
     robot(action, west), 0.7048).

% 2 states (153, 156): visited 660640 times, west 82590 times with mean reward 1.7968
rule(rule_80, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s2), obstacle(motion, static)],
     robot(action, west), 0.7246).

% 6 states (157, 158, 159, 160, 161, 162): visited 2208445 times, southwest 276037 times with mean reward 1.4661
rule(rule_81, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s3)],
     robot(action, southwest), 0.6833).

% state 163: visited 130765 times, northeast 16156 times with mean reward -1.4470
rule(rule_82, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s4), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, northeast), 0.3191).

% state 166: visited 193278 times, east 24402 times with mean reward -0.6084
rule(rule_83, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s4), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, east), 0.4240).

% state 164: visited 38834 times, north 4950 times with mean reward -0.7006
rule(rule_84, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s4), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, north), 0.4124).

% state 167: visited 393434 times, east 49200 times with mean reward 0.5316
rule(rule_85, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s4), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, east), 0.5665).

% 2 states (165, 168): visited 2072259 times, northeast 259661 times with mean reward -0.7673
rule(rule_86, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s4), obstacle(motion, static)],
     robot(action, northeast), 0.4041).

% 6 states (169, 170, 171, 172, 173, 174): visited 2285689 times, north 285604 times with mean reward 1.4957
rule(rule_87, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s5)],
     robot(action, north), 0.6870).

% 2 states (175, 178): visited 154067 times, north 19136 times with mean reward 1.6324
rule(rule_88, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s6), obstacle(motion, approaching)],
     robot(action, north), 0.7041).

% 2 states (176, 179): visited 105090 times, northwest 12988 times with mean reward 1.6324
rule(rule_89, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s6), obstacle(motion, receding)],
     robot(action, northwest), 0.7041).

% 2 states (177, 180): visited 707151 times, northwest 88330 times with mean reward 1.7954
rule(rule_90, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s6), obstacle(motion, static)],
     robot(action, northwest), 0.7244).

% state 181: visited 29708 times, northwest 3671 times with mean reward 1.7941
rule(rule_91, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s7), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, northwest), 0.7243).

% state 184: visited 26120 times, north 3317 times with mean reward 1.3636
rule(rule_92, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s7), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, north), 0.6704).

% 2 states (182, 185): visited 49220 times, west 6121 times with mean reward 1.7205
rule(rule_93, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s7), obstacle(motion, receding)],
     robot(action, west), 0.7151).

% 2 states (183, 186): visited 137499 times, west 16982 times with mean reward 1.8352
rule(rule_94, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s7), obstacle(motion, static)],
     robot(action, west), 0.7294).

% 2 states (187, 190): visited 32761 times, west 4282 times with mean reward 1.4528
rule(rule_95, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s8), obstacle(motion, approaching)],
     robot(action, west), 0.6816).

% 2 states (188, 191): visited 40927 times, north 5122 times with mean reward 1.6453
rule(rule_96, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s8), obstacle(motion, receding)],
     robot(action, north), 0.7057).

% state 189: visited 41431 times, north 5098 times with mean reward 1.8597
rule(rule_97, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s8), obstacle(ring, near), obstacle(motion, static)],
     robot(action, north), 0.7325).

% state 192: visited 43129 times, southwest 5457 times with mean reward 1.7149
rule(rule_98, [robot(zone, not_safe), target(sector, s4), obstacle(sector, s8), obstacle(ring, far), obstacle(motion, static)],
     robot(action, southwest), 0.7144).

% state 193: visited 19796 times, west 2462 times with mean reward 1.7563
rule(rule_99, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s1), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, west), 0.7195).

% state 196: visited 13646 times, southwest 1723 times with mean reward 1.0598
rule(rule_100, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s1), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, southwest), 0.6325).

% 2 states (194, 197): visited 39981 times, south 4974 times with mean reward 1.6333
rule(rule_101, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s1), obstacle(motion, receding)],
     robot(action, south), 0.7042).

% 2 states (195, 198): visited 86053 times, south 10982 times with mean reward 1.7670
rule(rule_102, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s1), obstacle(motion, static)],
     robot(action, south), 0.7209).

% 2 states (199, 202): visited 54953 times, south 6731 times with mean reward 1.5990
rule(rule_103, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s2), obstacle(motion, approaching)],
     robot(action, south), 0.6999).

% 2 states (200, 203): visited 48623 times, west 6074 times with mean reward 1.7160
rule(rule_104, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s2), obstacle(motion, receding)],
     robot(action, west), 0.7145).

% 2 states (201, 204): visited 139737 times, west 17519 times with mean reward 1.8193
rule(rule_105, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s2), obstacle(motion, static)],
     robot(action, west), 0.7274).

% 2 states (205, 208): visited 151308 times, south 19102 times with mean reward 1.6345
rule(rule_106, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s3), obstacle(motion, approaching)],
     robot(action, south), 0.7043).

% 2 states (206, 209): visited 104265 times, southwest 13152 times with mean reward 1.6164
rule(rule_107, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s3), obstacle(motion, receding)],
     robot(action, southwest), 0.7021).

% 2 states (207, 210): visited 704721 times, southwest 88432 times with mean reward 1.7926
rule(rule_108, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s3), obstacle(motion, static)],
     robot(action, southwest), 0.7241).

% 6 states (211, 212, 213, 214, 215, 216): visited 2264639 times, south 283667 times with mean reward 1.4909
rule(rule_109, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s4)],
     robot(action, south), 0.6864).

% state 217: visited 130653 times, north 16294 times with mean reward -1.4439
rule(rule_110, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s5), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, north), 0.3195).

% state 220: visited 194396 times, east 24389 times with mean reward -0.6103
rule(rule_111, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s5), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, east), 0.4237).

% state 218: visited 39847 times, northwest 4997 times with mean reward -0.7010
rule(rule_112, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s5), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, northwest), 0.4124).

% state 221: visited 398300 times, northeast 49334 times with mean reward 0.5267
rule(rule_113, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s5), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, northeast), 0.5658).

% 2 states (219, 222): visited 2063411 times, southeast 257696 times with mean reward -0.7693
rule(rule_114, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s5), obstacle(motion, static)],
     robot(action, southeast), 0.4038).

% 6 states (223, 224, 225, 226, 227, 228): visited 2200845 times, northwest 274280 times with mean reward 1.4733
rule(rule_115, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s6)],
     robot(action, northwest), 0.6842).

% 2 states (229, 232): visited 146148 times, northwest 18096 times with mean reward 1.6320
rule(rule_116, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s7), obstacle(motion, approaching)],
     robot(action, northwest), 0.7040).

% 2 states (230, 233): visited 97066 times, west 12036 times with mean reward 1.6375
rule(rule_117, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s7), obstacle(motion, receding)],
     robot(action, west), 0.7047).

% 2 states (231, 234): visited 654044 times, west 81782 times with mean reward 1.7875
rule(rule_118, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s7), obstacle(motion, static)],
     robot(action, west), 0.7234).

% state 235: visited 29038 times, west 3662 times with mean reward 1.7695
rule(rule_119, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s8), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, west), 0.7212).

% state 238: visited 24579 times, northwest 3024 times with mean reward 1.4226
rule(rule_120, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s8), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, northwest), 0.6778).

% 2 states (236, 239): visited 49430 times, southwest 6266 times with mean reward 1.7011
rule(rule_121, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s8), obstacle(motion, receding)],
     robot(action, southwest), 0.7126).

% 2 states (237, 240): visited 135475 times, southwest 16933 times with mean reward 1.8210
rule(rule_122, [robot(zone, not_safe), target(sector, s5), obstacle(sector, s8), obstacle(motion, static)],
     robot(action, southwest), 0.7276).

% 2 states (241, 244): visited 25134 times, west 3054 times with mean reward 1.6284
rule(rule_123, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s1), obstacle(motion, approaching)],
     robot(action, west), 0.7035).

% 2 states (242, 245): visited 24598 times, south 3094 times with mean reward 1.7091
rule(rule_124, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s1), obstacle(motion, receding)],
     robot(action, south), 0.7136).

% 2 states (243, 246): visited 69618 times, south 8626 times with mean reward 1.8419
rule(rule_125, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s1), obstacle(motion, static)],
     robot(action, south), 0.7302).

% 2 states (247, 250): visited 16535 times, south 2040 times with mean reward 1.5637
rule(rule_126, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s2), obstacle(motion, approaching)],
     robot(action, south), 0.6955).

% 2 states (248, 251): visited 20680 times, west 2539 times with mean reward 1.6644
rule(rule_127, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s2), obstacle(motion, receding)],
     robot(action, west), 0.7081).

% 2 states (249, 252): visited 46615 times, southeast 5783 times with mean reward 1.7448
rule(rule_128, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s2), obstacle(motion, static)],
     robot(action, southeast), 0.7181).

% state 253: visited 14983 times, south 1866 times with mean reward 1.8017
rule(rule_129, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s3), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, south), 0.7252).

% state 256: visited 12886 times, southeast 1542 times with mean reward 1.4086
rule(rule_130, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s3), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, southeast), 0.6761).

% 2 states (254, 257): visited 24634 times, southwest 3053 times with mean reward 1.7406
rule(rule_131, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s3), obstacle(motion, receding)],
     robot(action, southwest), 0.7176).

% 2 states (255, 258): visited 73179 times, southwest 8985 times with mean reward 1.8548
rule(rule_132, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s3), obstacle(motion, static)],
     robot(action, southwest), 0.7318).

% 2 states (259, 262): visited 75044 times, southeast 9446 times with mean reward 1.5923
rule(rule_133, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s4), obstacle(motion, approaching)],
     robot(action, southeast), 0.6990).

% 2 states (260, 263): visited 53412 times, south 6632 times with mean reward 1.6524
rule(rule_134, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s4), obstacle(motion, receding)],
     robot(action, south), 0.7066).

% 2 states (261, 264): visited 343321 times, south 42556 times with mean reward 1.8097
rule(rule_135, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s4), obstacle(motion, static)],
     robot(action, south), 0.7262).

% 6 states (265, 266, 267, 268, 269, 270): visited 1039739 times, southeast 129755 times with mean reward 1.4715
rule(rule_136, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s5)],
     robot(action, southeast), 0.6839).

% state 271: visited 60935 times, northwest 7458 times with mean reward -1.4419
rule(rule_137, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s6), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, northwest), 0.3198).

% state 274: visited 88400 times, north 11203 times with mean reward -0.6171
rule(rule_138, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s6), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, north), 0.4229).

% state 272: visited 18203 times, west 2280 times with mean reward -0.7197
rule(rule_139, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s6), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, west), 0.4100).

% state 275: visited 172156 times, north 21556 times with mean reward 0.5237
rule(rule_140, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s6), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, north), 0.5655).

% 2 states (273, 276): visited 895279 times, northwest 112041 times with mean reward -0.7675
rule(rule_141, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s6), obstacle(motion, static)],
     robot(action, northwest), 0.4041).

% 6 states (277, 278, 279, 280, 281, 282): visited 992739 times, west 124315 times with mean reward 1.4947
rule(rule_142, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s7)],
     robot(action, west), 0.6868).

% 2 states (283, 286): visited 67052 times, west 8381 times with mean reward 1.6014
rule(rule_143, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s8), obstacle(motion, approaching)],
     robot(action, west), 0.7002).

% 2 states (284, 287): visited 46928 times, southwest 5987 times with mean reward 1.6284
rule(rule_144, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s8), obstacle(motion, receding)],
     robot(action, southwest), 0.7035).

% 2 states (285, 288): visited 302009 times, southwest 37802 times with mean reward 1.8100
rule(rule_145, [robot(zone, not_safe), target(sector, s6), obstacle(sector, s8), obstacle(motion, static)],
     robot(action, southwest), 0.7263).

% 2 states (289, 292): visited 74416 times, southwest 9393 times with mean reward 1.5935
rule(rule_146, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s1), obstacle(motion, approaching)],
     robot(action, southwest), 0.6992).

% 2 states (290, 293): visited 53209 times, south 6807 times with mean reward 1.6490
rule(rule_147, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s1), obstacle(motion, receding)],
     robot(action, south), 0.7061).

% 2 states (291, 294): visited 335583 times, south 42314 times with mean reward 1.8033
rule(rule_148, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s1), obstacle(motion, static)],
     robot(action, south), 0.7254).

% state 295: visited 14794 times, south 1798 times with mean reward 1.7909
rule(rule_149, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s2), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, south), 0.7239).

% state 298: visited 12868 times, southwest 1633 times with mean reward 1.4029
rule(rule_150, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s2), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, southwest), 0.6754).

% 2 states (296, 299): visited 24967 times, southeast 3117 times with mean reward 1.7267
rule(rule_151, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s2), obstacle(motion, receding)],
     robot(action, southeast), 0.7158).

% 2 states (297, 300): visited 73017 times, southeast 9087 times with mean reward 1.8486
rule(rule_152, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s2), obstacle(motion, static)],
     robot(action, southeast), 0.7311).

% state 301: visited 9718 times, south 1173 times with mean reward 1.7758
rule(rule_153, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s3), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, south), 0.7220).

% state 304: visited 6380 times, southeast 811 times with mean reward 1.1282
rule(rule_154, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s3), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, southeast), 0.6410).

% 2 states (302, 305): visited 20619 times, southwest 2574 times with mean reward 1.6263
rule(rule_155, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s3), obstacle(motion, receding)],
     robot(action, southwest), 0.7033).

% state 303: visited 22543 times, east 2779 times with mean reward 1.8294
rule(rule_156, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s3), obstacle(ring, near), obstacle(motion, static)],
     robot(action, east), 0.7287).

% state 306: visited 22931 times, southwest 2779 times with mean reward 1.6851
rule(rule_157, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s3), obstacle(ring, far), obstacle(motion, static)],
     robot(action, southwest), 0.7106).

% state 307: visited 14095 times, southeast 1809 times with mean reward 1.7756
rule(rule_158, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s4), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, southeast), 0.7219).

% state 310: visited 11831 times, east 1460 times with mean reward 1.4130
rule(rule_159, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s4), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, east), 0.6766).

% 2 states (308, 311): visited 24325 times, south 3058 times with mean reward 1.7289
rule(rule_160, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s4), obstacle(motion, receding)],
     robot(action, south), 0.7161).

% 2 states (309, 312): visited 68317 times, south 8462 times with mean reward 1.8507
rule(rule_161, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s4), obstacle(motion, static)],
     robot(action, south), 0.7313).

% 2 states (313, 316): visited 67662 times, east 8588 times with mean reward 1.6371
rule(rule_162, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s5), obstacle(motion, approaching)],
     robot(action, east), 0.7046).

% 2 states (314, 317): visited 47065 times, southeast 5778 times with mean reward 1.6533
rule(rule_163, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s5), obstacle(motion, receding)],
     robot(action, southeast), 0.7067).

% 2 states (315, 318): visited 303310 times, southeast 37993 times with mean reward 1.8093
rule(rule_164, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s5), obstacle(motion, static)],
     robot(action, southeast), 0.7262).

% 6 states (319, 320, 321, 322, 323, 324): visited 996514 times, east 124887 times with mean reward 1.4978
rule(rule_165, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s6)],
     robot(action, east), 0.6872).

% state 325: visited 60428 times, northeast 7559 times with mean reward -1.4665
rule(rule_166, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s7), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, northeast), 0.3167).

% state 328: visited 88680 times, north 11060 times with mean reward -0.6092
rule(rule_167, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s7), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, north), 0.4238).

% state 326: visited 18690 times, southwest 2363 times with mean reward -0.6318
rule(rule_168, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s7), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, southwest), 0.4210).

% state 329: visited 174323 times, northwest 21924 times with mean reward 0.5222
rule(rule_169, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s7), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, northwest), 0.5653).

% 2 states (327, 330): visited 907195 times, west 113660 times with mean reward -0.7680
rule(rule_170, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s7), obstacle(motion, static)],
     robot(action, west), 0.4040).

% 6 states (331, 332, 333, 334, 335, 336): visited 1042167 times, southwest 129668 times with mean reward 1.4729
rule(rule_171, [robot(zone, not_safe), target(sector, s7), obstacle(sector, s8)],
     robot(action, southwest), 0.6841).

% 6 states (337, 338, 339, 340, 341, 342): visited 2277033 times, south 284508 times with mean reward 1.4926
rule(rule_172, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s1)],
     robot(action, south), 0.6866).

% 2 states (343, 346): visited 150237 times, south 18667 times with mean reward 1.6286
rule(rule_173, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s2), obstacle(motion, approaching)],
     robot(action, south), 0.7036).

% 2 states (344, 347): visited 103674 times, southeast 12878 times with mean reward 1.6364
rule(rule_174, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s2), obstacle(motion, receding)],
     robot(action, southeast), 0.7045).

% 2 states (345, 348): visited 712611 times, southeast 89303 times with mean reward 1.7976
rule(rule_175, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s2), obstacle(motion, static)],
     robot(action, southeast), 0.7247).

% state 349: visited 29615 times, southeast 3684 times with mean reward 1.8160
rule(rule_176, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s3), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, southeast), 0.7270).

% state 352: visited 25632 times, south 3176 times with mean reward 1.4030
rule(rule_177, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s3), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, south), 0.6754).

% 2 states (350, 353): visited 48279 times, east 6126 times with mean reward 1.6998
rule(rule_178, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s3), obstacle(motion, receding)],
     robot(action, east), 0.7125).

% 2 states (351, 354): visited 137939 times, east 17237 times with mean reward 1.8239
rule(rule_179, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s3), obstacle(motion, static)],
     robot(action, east), 0.7280).

% 2 states (355, 358): visited 32763 times, southeast 4059 times with mean reward 1.4789
rule(rule_180, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s4), obstacle(motion, approaching)],
     robot(action, southeast), 0.6849).

% 2 states (356, 359): visited 41661 times, south 5219 times with mean reward 1.6352
rule(rule_181, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s4), obstacle(motion, receding)],
     robot(action, south), 0.7044).

% state 357: visited 41783 times, northeast 5197 times with mean reward 1.8772
rule(rule_182, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s4), obstacle(ring, near), obstacle(motion, static)],
     robot(action, northeast), 0.7347).

% state 360: visited 42885 times, south 5218 times with mean reward 1.7254
rule(rule_183, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s4), obstacle(ring, far), obstacle(motion, static)],
     robot(action, south), 0.7157).

% 2 states (361, 364): visited 53794 times, northeast 6458 times with mean reward 1.6228
rule(rule_184, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s5), obstacle(motion, approaching)],
     robot(action, northeast), 0.7028).

% 2 states (362, 365): visited 50280 times, southeast 6097 times with mean reward 1.7197
rule(rule_185, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s5), obstacle(motion, receding)],
     robot(action, southeast), 0.7150).

% 2 states (363, 366): visited 133485 times, southeast 16754 times with mean reward 1.8240
rule(rule_186, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s5), obstacle(motion, static)],
     robot(action, southeast), 0.7280).

% 2 states (367, 370): visited 148728 times, northeast 18709 times with mean reward 1.6247
rule(rule_187, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s6), obstacle(motion, approaching)],
     robot(action, northeast), 0.7031).

% 2 states (368, 371): visited 99930 times, east 12349 times with mean reward 1.6252
rule(rule_188, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s6), obstacle(motion, receding)],
     robot(action, east), 0.7031).

% 2 states (369, 372): visited 650816 times, east 81634 times with mean reward 1.7921
rule(rule_189, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s6), obstacle(motion, static)],
     robot(action, east), 0.7240).

% 6 states (373, 374, 375, 376, 377, 378): visited 2192593 times, northeast 274315 times with mean reward 1.4715
rule(rule_190, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s7)],
     robot(action, northeast), 0.6839).

% state 379: visited 131142 times, southwest 16367 times with mean reward -1.4440
rule(rule_191, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s8), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, southwest), 0.3195).

% state 382: visited 194957 times, northwest 24382 times with mean reward -0.6171
rule(rule_192, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s8), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, northwest), 0.4229).

% state 380: visited 40003 times, northeast 4984 times with mean reward -0.6900
rule(rule_193, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s8), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, northeast), 0.4137).

% state 383: visited 390987 times, northwest 49022 times with mean reward 0.5211
rule(rule_194, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s8), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, northwest), 0.5651).

% 2 states (381, 384): visited 2062646 times, southwest 257778 times with mean reward -0.7714
rule(rule_195, [robot(zone, not_safe), target(sector, s8), obstacle(sector, s8), obstacle(motion, static)],
     robot(action, southwest), 0.4036).

% safe zone: 110158078 moves towards the target, mean reward -0.0073
rule(rule_196, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.4991).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_197, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_198, [robot(zone, collision)],
     robot(action, stop), 1.0000).
