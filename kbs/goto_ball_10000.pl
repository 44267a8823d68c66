% qlkb knowledge base: task goto_ball, 10000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 10000 --seed 1 --out FILE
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
%   episodes         10000       training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 9280 victories, 720 collisions, 0 timeouts;
% 50151 not-safe moves (learned), 502901 safe moves.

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
kb_meta(episodes, 10000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 9280).
kb_meta(training_collisions, 720).
kb_meta(training_timeouts, 0).

% state 1: visited 5559 times, southeast 678 times with mean reward -0.7153
%   Q: north -3.677770, northeast -3.688461, east -3.786295, southeast -2.152093, south -2.526282, southwest -2.548319, west -2.694921, northwest -2.636030
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1)],
     robot(action, southeast), 0.4106).

% state 2: visited 2594 times, east 333 times with mean reward 1.8318
%   Q: north 2.956058, northeast 3.971760, east 7.296374, southeast 5.737866, south 4.958548, southwest 4.189315, west 2.477376, northwest 2.372665
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2)],
     robot(action, east), 0.7290).

% state 3: visited 220 times, east 22 times with mean reward 1.9091
%   Q: north 7.621520, northeast 6.745001, east 7.821303, southeast 4.648114, south 3.257849, southwest 3.776673, west 3.026587, northwest 5.504720
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3)],
     robot(action, east), 0.7386).

% state 4: visited 3754 times, north 488 times with mean reward 1.7889
%   Q: north 6.588545, northeast 3.885111, east 2.471146, southeast 1.798394, south 2.550612, southwest 3.736397, west 4.706664, northwest 4.695078
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, north), 0.7236).

% state 5: visited 2343 times, west 282 times with mean reward 1.8050
%   Q: north 3.614271, northeast 2.733713, east 2.857479, southeast 4.294169, south 5.546230, southwest 6.274946, west 7.418089, northwest 4.205068
rule(rule_5, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, west), 0.7256).

% state 6: visited 6804 times, southwest 858 times with mean reward -0.7284
%   Q: north -3.981947, northeast -2.497707, east -2.550031, southeast -2.471510, south -2.565969, southwest -2.125460, west -3.977024, northwest -3.843237
rule(rule_6, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2)],
     robot(action, southwest), 0.4089).

% state 7: visited 3933 times, north 508 times with mean reward 1.8012
%   Q: north 7.395405, northeast 5.577154, east 5.405797, southeast 4.469226, south 3.197070, southwest 2.607042, west 3.539574, northwest 4.437063
rule(rule_7, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.7251).

% state 8: visited 163 times, west 16 times with mean reward 2.0000
%   Q: north 8.917292, northeast 6.143633, east 5.019571, southeast 4.251484, south 6.030315, southwest 5.954316, west 9.669790, northwest 7.940550
rule(rule_8, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4)],
     robot(action, west), 0.7500).

% state 9: visited 180 times, southwest 26 times with mean reward 1.8462
%   Q: north 3.164938, northeast 3.432806, east 4.173759, southeast 4.440480, south 6.591109, southwest 7.571891, west 7.553078, northwest 5.594803
rule(rule_9, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1)],
     robot(action, southwest), 0.7308).

% state 10: visited 3220 times, south 367 times with mean reward 1.7956
%   Q: north 3.307225, northeast 4.493462, east 5.670027, southeast 5.883464, south 7.662202, southwest 5.309518, west 3.672465, northwest 2.955441
rule(rule_10, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.7245).

% state 11: visited 6175 times, northwest 823 times with mean reward -0.6938
%   Q: north -2.089566, northeast -2.182040, east -2.207764, southeast -2.433478, south -3.549854, southwest -3.727409, west -3.654752, northwest -1.898422
rule(rule_11, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3)],
     robot(action, northwest), 0.4133).

% state 12: visited 2237 times, west 291 times with mean reward 1.8488
%   Q: north 4.670932, northeast 3.998792, east 2.321650, southeast 1.917220, south 2.805320, southwest 4.263822, west 6.956796, northwest 5.581085
rule(rule_12, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4)],
     robot(action, west), 0.7311).

% state 13: visited 3463 times, south 414 times with mean reward 1.7923
%   Q: north 3.352633, northeast 2.984107, east 3.551098, southeast 5.245339, south 7.708259, southwest 5.826477, west 5.541196, northwest 4.843782
rule(rule_13, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.7240).

% state 14: visited 296 times, east 45 times with mean reward 1.8222
%   Q: north 5.934372, northeast 7.256403, east 10.284498, southeast 9.553288, south 9.954684, southwest 7.362510, west 5.240881, northwest 5.517880
rule(rule_14, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2)],
     robot(action, east), 0.7278).

% state 15: visited 2179 times, east 278 times with mean reward 1.8381
%   Q: north 3.872070, northeast 4.885136, east 6.073394, southeast 3.149327, south 2.085288, southwest 1.621500, west 1.705567, northwest 3.054477
rule(rule_15, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3)],
     robot(action, east), 0.7298).

% state 16: visited 7031 times, northeast 906 times with mean reward -0.8024
%   Q: north -1.749915, northeast -1.648381, east -3.543408, southeast -3.332844, south -3.457336, southwest -1.730542, west -1.745352, northwest -1.711564
rule(rule_16, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4)],
     robot(action, northeast), 0.3997).

% safe zone: 502901 moves towards the target, mean reward 0.0608
rule(rule_17, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.5076).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_18, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_19, [robot(zone, collision)],
     robot(action, stop), 1.0000).
