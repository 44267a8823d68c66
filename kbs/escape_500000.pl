% qlkb knowledge base: task escape, 500000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 500000 --seed 1 --task escape --out FILE
%
% This file is data: kb_meta/2 and rule/4 facts only. Load it with the instinctive level's
% load_kb/1, e.g.  swipl prolog/instinctive.pl THIS_FILE  (it refuses anything else).
%
% rule(Id, Conditions, robot(action, Action), CF): when every condition is in the percept,
% the robot takes Action. CF of rules 1-17 = (mean reward received for the rule's action
% in training + 4) / 8; rules 18 and 19 follow from the zone definitions (CF 1).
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
%   task             escape      the goal whose KB is learned
%   gamma            0.9         discount factor of eq. 4, in [0, 1]
%   learning_rate    1/n         '1/n' (average of targets, 1/visits) or a number in (0, 1]; 1 is the paper's eq. 4
%   exit_update      carry       value of a move from the not-safe into the safe zone: 'carry' on to the next not-safe state (or episode end) through the safe-zone moves, or 'end' with its reward
%   epsilon          1.0         exploration in the not-safe zone: probability of a uniformly random move, else greedy
%   max_steps        600         episode step cap
%   episodes         500000      training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 280370 victories, 219630 collisions, 0 timeouts;
% 6416566 not-safe moves (learned), 0 safe moves.

kb_meta(format, 1).
kb_meta(goal, escape).
kb_meta(field_length, 6.05).
kb_meta(field_width, 4.05).
kb_meta(robot_radius, 0.09).
kb_meta(obstacle_radius, 0.09).
kb_meta(speed, 0.5).
kb_meta(dt, 0.1).
kb_meta(rad_vz, 0.1).
kb_meta(rad_col, 0.25).
kb_meta(rad_nz, 0.5).
kb_meta(task, escape).
kb_meta(gamma, 0.9).
kb_meta(learning_rate, '1/n').
kb_meta(exit_update, carry).
kb_meta(epsilon, 1.0).
kb_meta(max_steps, 600).
kb_meta(episodes, 500000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 280370).
kb_meta(training_collisions, 219630).
kb_meta(training_timeouts, 0).

% state 1: visited 441474 times, west 55363 times with mean reward 1.2349
%   Q: north 4.039699, northeast 3.660382, east 4.051372, southeast 6.003894, south 6.744648, southwest 6.662818, west 6.761175, northwest 5.892814
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1)],
     robot(action, west), 0.6544).

% state 2: visited 415458 times, east 51878 times with mean reward 2.1687
%   Q: north 7.050240, northeast 9.379971, east 10.899838, southeast 10.278270, south 9.992146, southwest 8.685395, west 6.664220, northwest 6.206901
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2)],
     robot(action, east), 0.7711).

% state 3: visited 359306 times, north 44629 times with mean reward 2.1539
%   Q: north 11.685272, northeast 11.350342, east 11.661595, southeast 9.983919, south 7.630577, southwest 6.950863, west 7.548831, northwest 9.719399
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3)],
     robot(action, north), 0.7692).

% state 4: visited 393941 times, north 49114 times with mean reward 2.1596
%   Q: north 10.811113, northeast 9.247780, east 6.951402, southeast 6.116540, south 6.598215, southwest 8.659272, west 9.942285, northwest 9.990866
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, north), 0.7700).

% state 5: visited 407728 times, west 50917 times with mean reward 2.1701
%   Q: north 7.019064, northeast 6.181093, east 6.626822, southeast 8.673407, south 9.983620, southwest 10.281829, west 10.876010, northwest 9.358004
rule(rule_5, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, west), 0.7713).

% state 6: visited 437648 times, east 55185 times with mean reward 1.2432
%   Q: north 3.996398, northeast 5.818733, east 6.690724, southeast 6.596617, south 6.674553, southwest 5.936430, west 3.993389, northwest 3.636405
rule(rule_6, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2)],
     robot(action, east), 0.6554).

% state 7: visited 395271 times, north 49645 times with mean reward 2.1621
%   Q: north 10.874346, northeast 10.052384, east 10.015349, southeast 8.720666, south 6.631696, southwest 6.180067, west 7.023609, northwest 9.315649
rule(rule_7, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.7703).

% state 8: visited 359592 times, west 45074 times with mean reward 2.1618
%   Q: north 11.451965, northeast 9.550407, east 7.412141, southeast 6.744581, south 7.387379, southwest 9.732124, west 11.481184, northwest 11.135956
rule(rule_8, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4)],
     robot(action, west), 0.7702).

% state 9: visited 364462 times, south 45910 times with mean reward 2.1546
%   Q: north 7.537037, northeast 6.886147, east 7.514291, southeast 9.683884, south 11.631259, southwest 11.300418, west 11.594069, northwest 9.907694
rule(rule_9, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1)],
     robot(action, south), 0.7693).

% state 10: visited 392179 times, south 48618 times with mean reward 2.1590
%   Q: north 6.543196, northeast 8.630220, east 9.895146, southeast 9.951007, south 10.772927, southwest 9.209215, west 6.951475, northwest 6.095868
rule(rule_10, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.7699).

% state 11: visited 447181 times, east 56351 times with mean reward 1.2409
%   Q: north 6.778169, northeast 6.694156, east 6.787497, southeast 5.917836, south 4.086950, southwest 3.706326, west 4.072390, northwest 6.046009
rule(rule_11, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3)],
     robot(action, east), 0.6551).

% state 12: visited 414066 times, west 51600 times with mean reward 2.1640
%   Q: north 9.798442, northeast 8.527839, east 6.476941, southeast 6.063757, south 6.887387, southwest 9.136026, west 10.706338, northwest 10.095414
rule(rule_12, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4)],
     robot(action, west), 0.7705).

% state 13: visited 388325 times, south 48785 times with mean reward 2.1621
%   Q: north 6.472976, northeast 6.054176, east 6.886948, southeast 9.191032, south 10.748554, southwest 9.907094, west 9.863035, northwest 8.568120
rule(rule_13, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.7703).

% state 14: visited 353835 times, south 44404 times with mean reward 2.1588
%   Q: north 7.379104, northeast 9.731108, east 11.419789, southeast 11.128508, south 11.444776, southwest 9.539173, west 7.336864, northwest 6.750128
rule(rule_14, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2)],
     robot(action, south), 0.7698).

% state 15: visited 413310 times, east 51828 times with mean reward 2.1686
%   Q: north 10.098076, northeast 10.416739, east 11.007330, southeast 9.453902, south 7.102218, southwest 6.297526, west 6.719440, northwest 8.772149
rule(rule_15, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3)],
     robot(action, east), 0.7711).

% state 16: visited 432790 times, west 54112 times with mean reward 1.2459
%   Q: north 6.340165, northeast 5.608332, east 3.697170, southeast 3.324740, south 3.684456, southwest 5.488973, west 6.343509, northwest 6.264713
rule(rule_16, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4)],
     robot(action, west), 0.6557).

% safe zone: the escape is complete; certain by definition
rule(rule_17, [robot(zone, safe)],
     robot(action, success), 1.0000).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_18, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_19, [robot(zone, collision)],
     robot(action, stop), 1.0000).
