% qlkb knowledge base: task goto_ball, 25000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 25000 --seed 1 --out FILE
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
%   task             goto_ball   the goal whose KB is learned
%   gamma            0.9         discount factor of eq. 4, in [0, 1]
%   learning_rate    1/n         '1/n' (average of targets, 1/visits) or a number in (0, 1]; 1 is the paper's eq. 4
%   exit_update      carry       value of a move from the not-safe into the safe zone: 'carry' on to the next not-safe state (or episode end) through the safe-zone moves, or 'end' with its reward
%   epsilon          1.0         exploration in the not-safe zone: probability of a uniformly random move, else greedy
%   max_steps        600         episode step cap
%   episodes         25000       training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 23232 victories, 1768 collisions, 0 timeouts;
% 123433 not-safe moves (learned), 1250624 safe moves.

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
kb_meta(episodes, 25000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 23232).
kb_meta(training_collisions, 1768).
kb_meta(training_timeouts, 0).

% state 1: visited 15437 times, southeast 1881 times with mean reward -0.6762
%   Q: north -3.671973, northeast -3.694163, east -3.892761, southeast -2.021681, south -2.476808, southwest -2.475134, west -2.552437, northwest -2.423213
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1)],
     robot(action, southeast), 0.4155).

% state 2: visited 5337 times, east 674 times with mean reward 1.8086
%   Q: north 3.355250, northeast 4.453568, east 7.483321, southeast 6.035598, south 5.345617, southwest 4.522346, west 2.819447, northwest 2.613553
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2)],
     robot(action, east), 0.7261).

% state 3: visited 580 times, north 79 times with mean reward 1.8861
%   Q: north 8.186400, northeast 7.561269, east 7.944533, southeast 5.236883, south 3.988416, southwest 4.089083, west 3.984814, northwest 5.623131
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3)],
     robot(action, north), 0.7358).

% state 4: visited 9155 times, north 1147 times with mean reward 1.7899
%   Q: north 7.048322, northeast 4.196858, east 2.933144, southeast 2.260336, south 2.810559, southwest 4.157232, west 5.129742, northwest 5.072687
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, north), 0.7237).

% state 5: visited 5506 times, west 676 times with mean reward 1.8033
%   Q: north 3.914955, northeast 3.090176, east 3.103057, southeast 4.721824, south 5.766527, southwest 6.356143, west 7.730539, northwest 4.694100
rule(rule_5, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, west), 0.7254).

% state 6: visited 16396 times, southwest 2049 times with mean reward -0.9058
%   Q: north -3.981381, northeast -2.575608, east -2.603703, southeast -2.589935, south -2.626668, southwest -2.421444, west -4.076301, northwest -3.966730
rule(rule_6, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2)],
     robot(action, southwest), 0.3868).

% state 7: visited 8951 times, north 1113 times with mean reward 1.8032
%   Q: north 7.668487, northeast 5.748556, east 5.721799, southeast 4.619245, south 3.363080, southwest 2.789490, west 3.769997, northwest 4.626034
rule(rule_7, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.7254).

% state 8: visited 454 times, west 63 times with mean reward 1.9048
%   Q: north 9.055710, northeast 6.673032, east 5.471883, southeast 4.236350, south 6.004190, southwest 7.089564, west 10.010903, northwest 8.486433
rule(rule_8, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4)],
     robot(action, west), 0.7381).

% state 9: visited 460 times, south 51 times with mean reward 1.7647
%   Q: north 3.723851, northeast 3.555087, east 4.283460, southeast 5.713845, south 7.838384, southwest 7.637966, west 7.710665, northwest 5.529604
rule(rule_9, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1)],
     robot(action, south), 0.7206).

% state 10: visited 7038 times, south 867 times with mean reward 1.8108
%   Q: north 3.526482, northeast 4.650424, east 5.988625, southeast 5.958081, south 7.947910, southwest 5.221757, west 3.791377, northwest 2.996918
rule(rule_10, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.7264).

% state 11: visited 16128 times, northwest 2041 times with mean reward -0.7511
%   Q: north -2.384053, northeast -2.411309, east -2.445031, southeast -2.536977, south -3.773628, southwest -3.819610, west -3.990436, northwest -2.140548
rule(rule_11, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3)],
     robot(action, northwest), 0.4061).

% state 12: visited 5459 times, west 689 times with mean reward 1.8389
%   Q: north 5.255106, northeast 4.287651, east 2.733270, southeast 2.459493, south 3.385080, southwest 4.312147, west 7.335492, northwest 5.826589
rule(rule_12, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4)],
     robot(action, west), 0.7299).

% state 13: visited 9232 times, south 1147 times with mean reward 1.7829
%   Q: north 3.644966, northeast 3.174628, east 3.815782, southeast 5.114825, south 7.921873, southwest 5.872448, west 5.965975, northwest 5.031848
rule(rule_13, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.7229).

% state 14: visited 880 times, east 113 times with mean reward 1.8761
%   Q: north 5.901245, northeast 7.612140, east 10.308348, southeast 9.864397, south 10.199398, southwest 7.653495, west 5.766813, northwest 6.403333
rule(rule_14, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2)],
     robot(action, east), 0.7345).

% state 15: visited 5078 times, east 641 times with mean reward 1.8190
%   Q: north 4.403768, northeast 5.360640, east 6.492061, southeast 3.588434, south 2.625741, southwest 2.003975, west 2.026950, northwest 3.568265
rule(rule_15, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3)],
     robot(action, east), 0.7274).

% state 16: visited 17342 times, northeast 2224 times with mean reward -0.7882
%   Q: north -2.092427, northeast -1.887939, east -3.704320, southeast -3.497720, south -3.479816, southwest -1.954263, west -2.062422, northwest -2.003460
rule(rule_16, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4)],
     robot(action, northeast), 0.4015).

% safe zone: 1250624 moves towards the target, mean reward 0.0617
rule(rule_17, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.5077).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_18, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_19, [robot(zone, collision)],
     robot(action, stop), 1.0000).
