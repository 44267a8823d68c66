% qlkb knowledge base: task goto_ball, 250000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 250000 --seed 1 --out FILE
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
%   episodes         250000      training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 232494 victories, 17506 collisions, 0 timeouts;
% 1203201 not-safe moves (learned), 12483183 safe moves.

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
kb_meta(episodes, 250000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 232494).
kb_meta(training_collisions, 17506).
kb_meta(training_timeouts, 0).

% state 1: visited 152887 times, southeast 18960 times with mean reward -0.7997
%   Q: north -3.813104, northeast -3.826669, east -4.093339, southeast -2.330731, south -2.645048, southwest -2.641146, west -2.682541, northwest -2.504559
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1)],
     robot(action, southeast), 0.4000).

% state 2: visited 51660 times, east 6499 times with mean reward 1.8055
%   Q: north 4.336527, northeast 5.282110, east 8.172969, southeast 6.716422, south 6.165632, southwest 5.097789, west 3.389506, northwest 3.234206
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2)],
     robot(action, east), 0.7257).

% state 3: visited 6828 times, east 880 times with mean reward 1.9080
%   Q: north 8.937992, northeast 8.723764, east 9.134614, southeast 6.483166, south 5.285616, southwest 4.842501, west 5.034853, northwest 6.324901
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3)],
     robot(action, east), 0.7385).

% state 4: visited 83160 times, north 10574 times with mean reward 1.7841
%   Q: north 7.816102, northeast 5.000244, east 3.793380, southeast 2.786012, south 3.396843, southwest 4.833013, west 5.949220, northwest 5.860415
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, north), 0.7230).

% state 5: visited 51829 times, west 6543 times with mean reward 1.8284
%   Q: north 4.465651, northeast 3.401812, east 3.545038, southeast 5.265182, south 6.414696, southwest 7.030523, west 8.531514, northwest 5.481164
rule(rule_5, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, west), 0.7285).

% state 6: visited 162884 times, southwest 20461 times with mean reward -0.8625
%   Q: north -4.067182, northeast -2.696048, east -2.927297, southeast -2.903921, south -2.917237, southwest -2.636263, west -4.362632, northwest -4.076401
rule(rule_6, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2)],
     robot(action, southwest), 0.3922).

% state 7: visited 85228 times, north 10659 times with mean reward 1.7907
%   Q: north 8.298262, northeast 6.371353, east 6.449833, southeast 5.199282, south 3.749345, southwest 3.160712, west 4.240507, northwest 5.422708
rule(rule_7, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.7238).

% state 8: visited 6518 times, north 845 times with mean reward 1.8473
%   Q: north 10.109975, northeast 7.316651, east 6.191452, southeast 5.640720, south 6.068051, southwest 7.422375, west 9.950910, northwest 9.600081
rule(rule_8, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4)],
     robot(action, north), 0.7309).

% state 9: visited 5963 times, west 757 times with mean reward 1.8639
%   Q: north 4.914297, northeast 4.643894, east 5.094236, southeast 6.417448, south 8.781954, southwest 8.649629, west 8.916181, northwest 5.899888
rule(rule_9, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1)],
     robot(action, west), 0.7330).

% state 10: visited 81229 times, south 10103 times with mean reward 1.7938
%   Q: north 4.008105, northeast 5.467509, east 6.726114, southeast 6.644929, south 8.608745, southwest 5.826980, west 4.520824, northwest 3.513477
rule(rule_10, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.7242).

% state 11: visited 158372 times, northwest 19765 times with mean reward -0.8973
%   Q: north -2.771010, northeast -2.740133, east -2.778951, southeast -2.552967, south -3.887448, southwest -3.948181, west -4.246737, northwest -2.533982
rule(rule_11, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3)],
     robot(action, northwest), 0.3878).

% state 12: visited 51609 times, west 6453 times with mean reward 1.8202
%   Q: north 6.107038, northeast 4.965118, east 3.392691, southeast 3.158129, south 4.131615, southwest 5.175133, west 8.164365, northwest 6.668252
rule(rule_12, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4)],
     robot(action, west), 0.7275).

% state 13: visited 87445 times, south 10887 times with mean reward 1.7830
%   Q: north 3.858720, northeast 3.357024, east 4.322969, southeast 5.605130, south 8.315309, southwest 6.361762, west 6.494744, northwest 5.335885
rule(rule_13, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.7229).

% state 14: visited 6789 times, east 854 times with mean reward 1.8700
%   Q: north 6.043545, northeast 7.463261, east 10.076292, southeast 9.692474, south 9.972548, southwest 7.347515, west 6.087828, northwest 5.713578
rule(rule_14, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2)],
     robot(action, east), 0.7338).

% state 15: visited 48513 times, east 6024 times with mean reward 1.8038
%   Q: north 5.430293, northeast 6.116560, east 7.436825, southeast 4.594200, south 3.578912, southwest 2.614902, west 2.742296, northwest 4.464694
rule(rule_15, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3)],
     robot(action, east), 0.7255).

% state 16: visited 162287 times, southwest 20674 times with mean reward -1.0587
%   Q: north -2.541017, northeast -2.347546, east -4.063074, southeast -3.805108, south -3.740805, southwest -2.342950, west -2.550757, northwest -2.510187
rule(rule_16, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4)],
     robot(action, southwest), 0.3677).

% safe zone: 12483183 moves towards the target, mean reward 0.0622
rule(rule_17, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.5078).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_18, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_19, [robot(zone, collision)],
     robot(action, stop), 1.0000).
