% qlkb knowledge base: task goto_ball, 2000000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 2000000 --seed 1 --rad-nz 0.45 --epsilon 0.5 --rings 2 --motion --side --train-obstacles 12 --train-moving 6 --train-speed-max 0.45 --collision-band learn --out FILE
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
%   rad_nz           0.45        not-safe-zone radius around the closest obstacle (m)
%   task             goto_ball   the goal whose KB is learned
%   gamma            0.9         discount factor of eq. 4, in [0, 1]
%   learning_rate    1/n         '1/n' (average of targets, 1/visits) or a number in (0, 1]; 1 is the paper's eq. 4
%   exit_update      carry       value of a move from the not-safe into the safe zone: 'carry' on to the next not-safe state (or episode end) through the safe-zone moves, or 'end' with its reward
%   epsilon          0.5         exploration in the not-safe zone: probability of a uniformly random move, else greedy
%   max_steps        600         episode step cap
%   rings            2           equal distance rings of the closest obstacle inside the not-safe band, 1..3 (1: the paper, no ring condition)
%   motion           True        the state tells whether the closest obstacle is approaching, receding or static
%   side             True        the state tells on which side of the goal's direction the closest obstacle lies: left (counter-clockwise of it, or on its line) or right
%   train_obstacles  12          obstacles in each training episode, 1..32
%   train_moving     6           how many of the training obstacles move (straight, bouncing off the walls)
%   train_speed_max  0.45        fastest moving training obstacle (m/s)
%   collision_band   learn       the collision zone: 'stop' (rule 19, training episodes end there: the paper) or 'learn' (episodes end on contact, the band's states are learned as rules)
%   episodes         2000000     training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 1781918 victories, 218047 collisions, 35 timeouts;
% 37945266 not-safe moves (learned), 91275285 safe moves.
%
% Abstraction: 4 quadrants, 2 rings (near, far), motion (approaching, receding, static), the obstacle's side of the goal's direction (left, right): 192 states, in the not-safe zone
% and in the collision band (learned: Q-table rows N+1..2N are the band's states).
% Least-visited row: 14, 0 updates; 168 rows never visited.
% Rules: the 192 not-safe states merged into 47 rules and the 192 band states
% into 44 rules, each deciding exactly as the per-state table, plus the safe and victory
% rules: 386 rules before merging, 93 after. A merged rule's CF is the normalised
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
kb_meta(rad_nz, 0.45).
kb_meta(task, goto_ball).
kb_meta(gamma, 0.9).
kb_meta(learning_rate, '1/n').
kb_meta(exit_update, carry).
kb_meta(epsilon, 0.5).
kb_meta(max_steps, 600).
kb_meta(rings, 2).
kb_meta(motion, true).
kb_meta(side, true).
kb_meta(train_obstacles, 12).
kb_meta(train_moving, 6).
kb_meta(train_speed_max, 0.45).
kb_meta(collision_band, learn).
kb_meta(episodes, 2000000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 1781918).
kb_meta(training_collisions, 218047).
kb_meta(training_timeouts, 35).
kb_meta(states, 192).
kb_meta(rules_before_merging, 386).
kb_meta(rules_after_merging, 93).
kb_meta(least_visited_state, 14).
kb_meta(least_state_visits, 0).
kb_meta(states_never_visited, 168).

% 2 states (1, 7): visited 1067090 times, southwest 588520 times with mean reward -0.5377
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(motion, approaching), obstacle(side, left)],
     robot(action, southwest), 0.4328).

% 2 states (3, 9): visited 398732 times, southeast 224474 times with mean reward 0.7058
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(motion, receding), obstacle(side, left)],
     robot(action, southeast), 0.5882).

% 2 states (5, 11): visited 1422635 times, southeast 800962 times with mean reward 0.2500
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(motion, static), obstacle(side, left)],
     robot(action, southeast), 0.5313).

% 6 states (2, 4, 6, 8, 10, 12): visited 1407080 times, northwest 790707 times with mean reward -0.0054
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(side, right)],
     robot(action, northwest), 0.4993).

% 12 states (13, 14, 15, 16, 17, 18, 19, 20, ... 24): visited 1947204 times, east 1087198 times with mean reward 1.1143
rule(rule_5, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2)],
     robot(action, east), 0.6393).

% 4 states (25, 26, 31, 32): visited 155815 times, northeast 85895 times with mean reward 1.3594
rule(rule_6, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(motion, approaching)],
     robot(action, northeast), 0.6699).

% 2 states (27, 33): visited 26861 times, north 14151 times with mean reward 1.3983
rule(rule_7, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(motion, receding), obstacle(side, left)],
     robot(action, north), 0.6748).

% 2 states (28, 34): visited 48850 times, east 27253 times with mean reward 1.3981
rule(rule_8, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(motion, receding), obstacle(side, right)],
     robot(action, east), 0.6748).

% 2 states (29, 35): visited 90014 times, north 50439 times with mean reward 1.4962
rule(rule_9, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(motion, static), obstacle(side, left)],
     robot(action, north), 0.6870).

% 2 states (30, 36): visited 155869 times, east 87718 times with mean reward 1.3932
rule(rule_10, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(motion, static), obstacle(side, right)],
     robot(action, east), 0.6741).

% 12 states (37, 38, 39, 40, 41, 42, 43, 44, ... 48): visited 2684518 times, north 1510392 times with mean reward 1.0164
rule(rule_11, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, north), 0.6271).

% 12 states (49, 50, 51, 52, 53, 54, 55, 56, ... 60): visited 2029459 times, west 1139029 times with mean reward 1.1130
rule(rule_12, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, west), 0.6391).

% state 61: visited 158856 times, east 89568 times with mean reward -1.1045
rule(rule_13, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, near), obstacle(motion, approaching), obstacle(side, left)],
     robot(action, east), 0.3619).

% state 63: visited 28804 times, northeast 16308 times with mean reward 0.1155
rule(rule_14, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, near), obstacle(motion, receding), obstacle(side, left)],
     robot(action, northeast), 0.5144).

% state 65: visited 146021 times, northeast 82024 times with mean reward -0.1801
rule(rule_15, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, near), obstacle(motion, static), obstacle(side, left)],
     robot(action, northeast), 0.4775).

% 3 states (62, 64, 66): visited 615003 times, southwest 346384 times with mean reward -0.4128
rule(rule_16, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, near), obstacle(side, right)],
     robot(action, southwest), 0.4484).

% 3 states (67, 69, 71): visited 1086386 times, northeast 609709 times with mean reward 0.1585
rule(rule_17, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, far), obstacle(side, left)],
     robot(action, northeast), 0.5198).

% state 68: visited 558188 times, southeast 313185 times with mean reward -0.2912
rule(rule_18, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, far), obstacle(motion, approaching), obstacle(side, right)],
     robot(action, southeast), 0.4636).

% state 70: visited 351272 times, southwest 197502 times with mean reward 0.7570
rule(rule_19, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, far), obstacle(motion, receding), obstacle(side, right)],
     robot(action, southwest), 0.5946).

% state 72: visited 1085535 times, southwest 610514 times with mean reward 0.3810
rule(rule_20, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, far), obstacle(motion, static), obstacle(side, right)],
     robot(action, southwest), 0.5476).

% 12 states (73, 74, 75, 76, 77, 78, 79, 80, ... 84): visited 2577842 times, north 1449325 times with mean reward 1.0166
rule(rule_21, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.6271).

% 4 states (85, 86, 91, 92): visited 152125 times, northwest 83694 times with mean reward 1.3919
rule(rule_22, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, approaching)],
     robot(action, northwest), 0.6740).

% 2 states (87, 93): visited 47796 times, west 26715 times with mean reward 1.4314
rule(rule_23, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, receding), obstacle(side, left)],
     robot(action, west), 0.6789).

% 2 states (88, 94): visited 29155 times, north 15968 times with mean reward 1.4545
rule(rule_24, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, receding), obstacle(side, right)],
     robot(action, north), 0.6818).

% 2 states (89, 95): visited 149635 times, west 84050 times with mean reward 1.4605
rule(rule_25, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, static), obstacle(side, left)],
     robot(action, west), 0.6826).

% 2 states (90, 96): visited 87413 times, north 48947 times with mean reward 1.5324
rule(rule_26, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, static), obstacle(side, right)],
     robot(action, north), 0.6915).

% 4 states (97, 98, 103, 104): visited 147154 times, southwest 82128 times with mean reward 1.3899
rule(rule_27, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, approaching)],
     robot(action, southwest), 0.6737).

% 2 states (99, 105): visited 29772 times, south 16616 times with mean reward 1.4860
rule(rule_28, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, receding), obstacle(side, left)],
     robot(action, south), 0.6857).

% 2 states (100, 106): visited 48435 times, west 27222 times with mean reward 1.4250
rule(rule_29, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, receding), obstacle(side, right)],
     robot(action, west), 0.6781).

% 2 states (101, 107): visited 88239 times, south 49647 times with mean reward 1.5770
rule(rule_30, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, static), obstacle(side, left)],
     robot(action, south), 0.6971).

% 2 states (102, 108): visited 149185 times, west 83762 times with mean reward 1.4748
rule(rule_31, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, static), obstacle(side, right)],
     robot(action, west), 0.6844).

% 12 states (109, 110, 111, 112, 113, 114, 115, 116, ... 120): visited 2594365 times, south 1458587 times with mean reward 1.0165
rule(rule_32, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.6271).

% state 121: visited 326061 times, northeast 183452 times with mean reward -1.0400
rule(rule_33, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(ring, near), obstacle(motion, approaching), obstacle(side, left)],
     robot(action, northeast), 0.3700).

% state 123: visited 47903 times, northwest 26615 times with mean reward 0.4458
rule(rule_34, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(ring, near), obstacle(motion, receding), obstacle(side, left)],
     robot(action, northwest), 0.5557).

% state 125: visited 302838 times, northwest 170450 times with mean reward -0.1477
rule(rule_35, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(ring, near), obstacle(motion, static), obstacle(side, left)],
     robot(action, northwest), 0.4815).

% 3 states (127, 129, 131): visited 1873693 times, northwest 1052620 times with mean reward 0.1858
rule(rule_36, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(ring, far), obstacle(side, left)],
     robot(action, northwest), 0.5232).

% 6 states (122, 124, 126, 128, 130, 132): visited 1351665 times, southeast 758785 times with mean reward 0.0487
rule(rule_37, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(side, right)],
     robot(action, southeast), 0.5061).

% 12 states (133, 134, 135, 136, 137, 138, 139, 140, ... 144): visited 2049432 times, west 1152285 times with mean reward 1.0697
rule(rule_38, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4)],
     robot(action, west), 0.6337).

% 12 states (145, 146, 147, 148, 149, 150, 151, 152, ... 156): visited 2496029 times, south 1404097 times with mean reward 1.0093
rule(rule_39, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.6262).

% 4 states (157, 158, 163, 164): visited 143287 times, southeast 79305 times with mean reward 1.4413
rule(rule_40, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(motion, approaching)],
     robot(action, southeast), 0.6802).

% 2 states (159, 165): visited 46889 times, east 26316 times with mean reward 1.4547
rule(rule_41, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(motion, receding), obstacle(side, left)],
     robot(action, east), 0.6818).

% 2 states (160, 166): visited 31821 times, south 17668 times with mean reward 1.5164
rule(rule_42, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(motion, receding), obstacle(side, right)],
     robot(action, south), 0.6895).

% 2 states (161, 167): visited 142967 times, east 80048 times with mean reward 1.5313
rule(rule_43, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(motion, static), obstacle(side, left)],
     robot(action, east), 0.6914).

% 2 states (162, 168): visited 87110 times, south 48871 times with mean reward 1.5800
rule(rule_44, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(motion, static), obstacle(side, right)],
     robot(action, south), 0.6975).

% 12 states (169, 170, 171, 172, 173, 174, 175, 176, ... 180): visited 2117648 times, east 1174951 times with mean reward 1.0576
rule(rule_45, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3)],
     robot(action, east), 0.6322).

% 6 states (181, 183, 185, 187, 189, 191): visited 1310070 times, southwest 736040 times with mean reward 0.0600
rule(rule_46, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle(side, left)],
     robot(action, southwest), 0.5075).

% 6 states (182, 184, 186, 188, 190, 192): visited 2305150 times, northeast 1297826 times with mean reward 0.1015
rule(rule_47, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle(side, right)],
     robot(action, northeast), 0.5127).

% 16 states (1, 2, 7, 8, 49, 50, 55, 56, ... 152) in the collision band: visited 260726 times, southwest 146425 times with mean reward -0.7074
rule(rule_48, [robot(zone, collision), obstacle(quadrant, r1), obstacle(motion, approaching)],
     robot(action, southwest), 0.4116).

% 4 states (3, 4, 9, 10) in the collision band: visited 6542 times, southwest 3669 times with mean reward 0.6743
rule(rule_49, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r1), obstacle(motion, receding)],
     robot(action, southwest), 0.5843).

% 4 states (51, 52, 57, 58) in the collision band: visited 3809 times, southwest 2148 times with mean reward 0.4423
rule(rule_50, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r1), obstacle(motion, receding)],
     robot(action, southwest), 0.5553).

% 2 states (99, 105) in the collision band: visited 1141 times, west 617 times with mean reward 0.2447
rule(rule_51, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, receding), obstacle(side, left)],
     robot(action, west), 0.5306).

% 2 states (100, 106) in the collision band: visited 1780 times, southwest 952 times with mean reward 0.3351
rule(rule_52, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, receding), obstacle(side, right)],
     robot(action, southwest), 0.5419).

% 4 states (147, 148, 153, 154) in the collision band: visited 4208 times, west 1964 times with mean reward 0.2836
rule(rule_53, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r1), obstacle(motion, receding)],
     robot(action, west), 0.5355).

% 4 states (5, 6, 11, 12) in the collision band: visited 62422 times, southwest 34855 times with mean reward 0.3836
rule(rule_54, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r1), obstacle(motion, static)],
     robot(action, southwest), 0.5480).

% 4 states (53, 54, 59, 60) in the collision band: visited 33389 times, south 18408 times with mean reward 0.0119
rule(rule_55, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r1), obstacle(motion, static)],
     robot(action, south), 0.5015).

% 2 states (101, 107) in the collision band: visited 4443 times, west 1883 times with mean reward -0.1216
rule(rule_56, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, static), obstacle(side, left)],
     robot(action, west), 0.4848).

% 2 states (102, 108) in the collision band: visited 7334 times, south 3443 times with mean reward -0.2245
rule(rule_57, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, static), obstacle(side, right)],
     robot(action, south), 0.4719).

% 4 states (149, 150, 155, 156) in the collision band: visited 41706 times, west 22701 times with mean reward 0.0315
rule(rule_58, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r1), obstacle(motion, static)],
     robot(action, west), 0.5039).

% 16 states (13, 14, 19, 20, 61, 62, 67, 68, ... 164) in the collision band: visited 266164 times, southeast 149295 times with mean reward -0.6695
rule(rule_59, [robot(zone, collision), obstacle(quadrant, r2), obstacle(motion, approaching)],
     robot(action, southeast), 0.4163).

% 4 states (15, 16, 21, 22) in the collision band: visited 3077 times, southeast 1751 times with mean reward 0.4146
rule(rule_60, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r2), obstacle(motion, receding)],
     robot(action, southeast), 0.5518).

% 2 states (63, 69) in the collision band: visited 2488 times, east 255 times with mean reward 0.3882
rule(rule_61, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r2), obstacle(motion, receding), obstacle(side, left)],
     robot(action, east), 0.5485).

% 2 states (64, 70) in the collision band: visited 4145 times, southeast 2280 times with mean reward 0.6570
rule(rule_62, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r2), obstacle(motion, receding), obstacle(side, right)],
     robot(action, southeast), 0.5821).

% 4 states (111, 112, 117, 118) in the collision band: visited 4245 times, southeast 2391 times with mean reward 0.5040
rule(rule_63, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r2), obstacle(motion, receding)],
     robot(action, southeast), 0.5630).

% 2 states (159, 165) in the collision band: visited 1723 times, southeast 728 times with mean reward 0.2706
rule(rule_64, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r2), obstacle(motion, receding), obstacle(side, left)],
     robot(action, southeast), 0.5338).

% 2 states (160, 166) in the collision band: visited 1154 times, south 359 times with mean reward 0.1783
rule(rule_65, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r2), obstacle(motion, receding), obstacle(side, right)],
     robot(action, south), 0.5223).

% 4 states (17, 18, 23, 24) in the collision band: visited 33122 times, south 18571 times with mean reward 0.0073
rule(rule_66, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r2), obstacle(motion, static)],
     robot(action, south), 0.5009).

% 4 states (65, 66, 71, 72) in the collision band: visited 64018 times, southeast 35645 times with mean reward 0.4018
rule(rule_67, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r2), obstacle(motion, static)],
     robot(action, southeast), 0.5502).

% 4 states (113, 114, 119, 120) in the collision band: visited 40149 times, east 22428 times with mean reward 0.0587
rule(rule_68, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r2), obstacle(motion, static)],
     robot(action, east), 0.5073).

% 4 states (161, 162, 167, 168) in the collision band: visited 10635 times, southeast 5557 times with mean reward -0.1371
rule(rule_69, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r2), obstacle(motion, static)],
     robot(action, southeast), 0.4829).

% 16 states (25, 26, 31, 32, 73, 74, 79, 80, ... 176) in the collision band: visited 266488 times, northeast 130852 times with mean reward -0.7066
rule(rule_70, [robot(zone, collision), obstacle(quadrant, r3), obstacle(motion, approaching)],
     robot(action, northeast), 0.4117).

% 4 states (27, 28, 33, 34) in the collision band: visited 2900 times, east 1546 times with mean reward 0.1125
rule(rule_71, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r3), obstacle(motion, receding)],
     robot(action, east), 0.5141).

% 4 states (75, 76, 81, 82) in the collision band: visited 3812 times, northeast 1752 times with mean reward 0.4555
rule(rule_72, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r3), obstacle(motion, receding)],
     robot(action, northeast), 0.5569).

% 2 states (123, 129) in the collision band: visited 3913 times, northeast 2070 times with mean reward 0.6531
rule(rule_73, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r3), obstacle(motion, receding), obstacle(side, left)],
     robot(action, northeast), 0.5816).

% 2 states (124, 130) in the collision band: visited 2786 times, east 1421 times with mean reward 0.5018
rule(rule_74, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r3), obstacle(motion, receding), obstacle(side, right)],
     robot(action, east), 0.5627).

% 4 states (171, 172, 177, 178) in the collision band: visited 3806 times, northeast 1908 times with mean reward 0.4460
rule(rule_75, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r3), obstacle(motion, receding)],
     robot(action, northeast), 0.5558).

% 2 states (29, 35) in the collision band: visited 3963 times, east 1620 times with mean reward -0.0698
rule(rule_76, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r3), obstacle(motion, static), obstacle(side, left)],
     robot(action, east), 0.4913).

% 2 states (30, 36) in the collision band: visited 7502 times, northeast 3526 times with mean reward -0.3304
rule(rule_77, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r3), obstacle(motion, static), obstacle(side, right)],
     robot(action, northeast), 0.4587).

% 4 states (77, 78, 83, 84) in the collision band: visited 40839 times, east 22980 times with mean reward 0.0400
rule(rule_78, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r3), obstacle(motion, static)],
     robot(action, east), 0.5050).

% 4 states (125, 126, 131, 132) in the collision band: visited 62085 times, northeast 34853 times with mean reward 0.3810
rule(rule_79, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r3), obstacle(motion, static)],
     robot(action, northeast), 0.5476).

% 4 states (173, 174, 179, 180) in the collision band: visited 34164 times, north 19156 times with mean reward -0.0333
rule(rule_80, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r3), obstacle(motion, static)],
     robot(action, north), 0.4958).

% 16 states (37, 38, 43, 44, 85, 86, 91, 92, ... 188) in the collision band: visited 291166 times, northwest 162464 times with mean reward -0.6239
rule(rule_81, [robot(zone, collision), obstacle(quadrant, r4), obstacle(motion, approaching)],
     robot(action, northwest), 0.4220).

% 4 states (39, 40, 45, 46) in the collision band: visited 4313 times, northwest 2074 times with mean reward 0.4368
rule(rule_82, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r4), obstacle(motion, receding)],
     robot(action, northwest), 0.5546).

% 2 states (87, 93) in the collision band: visited 1784 times, north 913 times with mean reward 0.2541
rule(rule_83, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, receding), obstacle(side, left)],
     robot(action, north), 0.5318).

% 2 states (88, 94) in the collision band: visited 1051 times, northwest 374 times with mean reward 0.2246
rule(rule_84, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, receding), obstacle(side, right)],
     robot(action, northwest), 0.5281).

% 4 states (135, 136, 141, 142) in the collision band: visited 3126 times, northwest 1702 times with mean reward 0.4154
rule(rule_85, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r4), obstacle(motion, receding)],
     robot(action, northwest), 0.5519).

% 4 states (183, 184, 189, 190) in the collision band: visited 7163 times, northwest 3224 times with mean reward 0.6675
rule(rule_86, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r4), obstacle(motion, receding)],
     robot(action, northwest), 0.5834).

% 4 states (41, 42, 47, 48) in the collision band: visited 40230 times, west 22529 times with mean reward 0.1088
rule(rule_87, [robot(zone, collision), target(quadrant, r1), obstacle(quadrant, r4), obstacle(motion, static)],
     robot(action, west), 0.5136).

% 2 states (89, 95) in the collision band: visited 6877 times, north 3492 times with mean reward -0.1884
rule(rule_88, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, static), obstacle(side, left)],
     robot(action, north), 0.4764).

% 2 states (90, 96) in the collision band: visited 3826 times, west 2138 times with mean reward -0.0921
rule(rule_89, [robot(zone, collision), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, static), obstacle(side, right)],
     robot(action, west), 0.4885).

% 4 states (137, 138, 143, 144) in the collision band: visited 31952 times, north 14294 times with mean reward -0.0325
rule(rule_90, [robot(zone, collision), target(quadrant, r3), obstacle(quadrant, r4), obstacle(motion, static)],
     robot(action, north), 0.4959).

% 4 states (185, 186, 191, 192) in the collision band: visited 65227 times, northwest 36078 times with mean reward 0.3993
rule(rule_91, [robot(zone, collision), target(quadrant, r4), obstacle(quadrant, r4), obstacle(motion, static)],
     robot(action, northwest), 0.5499).

% safe zone: 91275285 moves towards the target, mean reward -0.0060
rule(rule_92, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.4992).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_93, [robot(zone, victory)],
     robot(action, success), 1.0000).
