% qlkb knowledge base: task goto_ball, 500000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 500000 --seed 1 --out FILE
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
%   episodes         500000      training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 464966 victories, 35034 collisions, 0 timeouts;
% 2395975 not-safe moves (learned), 24973266 safe moves.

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
kb_meta(episodes, 500000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 464966).
kb_meta(training_collisions, 35034).
kb_meta(training_timeouts, 0).

% state 1: visited 309929 times, southeast 38546 times with mean reward -0.8085
%   Q: north -3.871805, northeast -3.866865, east -4.117295, southeast -2.382330, south -2.686795, southwest -2.687840, west -2.718367, northwest -2.511690
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1)],
     robot(action, southeast), 0.3989).

% state 2: visited 103240 times, east 12943 times with mean reward 1.8126
%   Q: north 4.466582, northeast 5.471479, east 8.404699, southeast 6.909179, south 6.355777, southwest 5.281372, west 3.542254, northwest 3.376179
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2)],
     robot(action, east), 0.7266).

% state 3: visited 13616 times, east 1660 times with mean reward 1.9072
%   Q: north 9.100405, northeast 8.886630, east 9.362177, southeast 6.637186, south 5.365881, southwest 4.959602, west 5.371604, northwest 6.470350
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3)],
     robot(action, east), 0.7384).

% state 4: visited 166848 times, north 21185 times with mean reward 1.7890
%   Q: north 8.034719, northeast 5.230755, east 3.994124, southeast 2.956998, south 3.559930, southwest 5.016558, west 6.167012, northwest 6.059293
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, north), 0.7236).

% state 5: visited 103483 times, west 12979 times with mean reward 1.8216
%   Q: north 4.661219, northeast 3.596372, east 3.768898, southeast 5.462958, south 6.612359, southwest 7.184598, west 8.683327, northwest 5.734453
rule(rule_5, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, west), 0.7277).

% state 6: visited 316420 times, southwest 39781 times with mean reward -0.8662
%   Q: north -4.075215, northeast -2.758208, east -2.974891, southeast -2.946213, south -2.961820, southwest -2.678558, west -4.389929, northwest -4.078567
rule(rule_6, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2)],
     robot(action, southwest), 0.3917).

% state 7: visited 169113 times, north 21104 times with mean reward 1.7856
%   Q: north 8.414831, northeast 6.476070, east 6.592998, southeast 5.347957, south 3.879689, southwest 3.341506, west 4.406661, northwest 5.635981
rule(rule_7, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.7232).

% state 8: visited 13545 times, west 1673 times with mean reward 1.8840
%   Q: north 9.991706, northeast 7.342393, east 6.122160, southeast 5.700024, south 6.104194, southwest 7.485222, west 10.107132, northwest 9.709157
rule(rule_8, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4)],
     robot(action, west), 0.7355).

% state 9: visited 12429 times, west 1579 times with mean reward 1.8784
%   Q: north 5.176384, northeast 4.870948, east 5.339692, southeast 6.413524, south 8.946516, southwest 8.764526, west 9.065379, northwest 6.217606
rule(rule_9, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1)],
     robot(action, west), 0.7348).

% state 10: visited 167153 times, south 20978 times with mean reward 1.7869
%   Q: north 4.151593, northeast 5.620189, east 6.877906, southeast 6.766704, south 8.680953, southwest 5.937908, west 4.665318, northwest 3.626337
rule(rule_10, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.7234).

% state 11: visited 319494 times, northwest 39959 times with mean reward -0.8624
%   Q: north -2.835320, northeast -2.824093, east -2.858266, southeast -2.645064, south -3.955289, southwest -3.989951, west -4.274421, northwest -2.583196
rule(rule_11, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3)],
     robot(action, northwest), 0.3922).

% state 12: visited 104207 times, west 13017 times with mean reward 1.8219
%   Q: north 6.305862, northeast 5.141384, east 3.522332, southeast 3.334803, south 4.352589, southwest 5.400535, west 8.386418, northwest 6.894454
rule(rule_12, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4)],
     robot(action, west), 0.7277).

% state 13: visited 169622 times, south 21393 times with mean reward 1.7766
%   Q: north 3.960145, northeast 3.434207, east 4.430027, southeast 5.704145, south 8.381454, southwest 6.480713, west 6.611804, northwest 5.418323
rule(rule_13, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.7221).

% state 14: visited 13545 times, east 1688 times with mean reward 1.8851
%   Q: north 6.054187, northeast 7.421786, east 10.131008, southeast 9.722115, south 9.908090, southwest 7.311423, west 6.156375, northwest 5.731822
rule(rule_14, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2)],
     robot(action, east), 0.7356).

% state 15: visited 97432 times, east 12106 times with mean reward 1.8092
%   Q: north 5.676095, northeast 6.333860, east 7.718130, southeast 4.845788, south 3.818545, southwest 2.837923, west 2.983397, northwest 4.702986
rule(rule_15, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3)],
     robot(action, east), 0.7261).

% state 16: visited 315899 times, northeast 39562 times with mean reward -0.8415
%   Q: north -2.658356, northeast -2.434674, east -4.164115, southeast -3.882454, south -3.840444, southwest -2.472844, west -2.673104, northwest -2.630732
rule(rule_16, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4)],
     robot(action, northeast), 0.3948).

% safe zone: 24973266 moves towards the target, mean reward 0.0622
rule(rule_17, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.5078).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_18, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_19, [robot(zone, collision)],
     robot(action, stop), 1.0000).
