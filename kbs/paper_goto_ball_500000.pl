% qlkb knowledge base: task goto_ball, 500000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 500000 --seed 1 --learning-rate 1 --exit-update end --out FILE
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
%   learning_rate    1           '1/n' (average of targets, 1/visits) or a number in (0, 1]; 1 is the paper's eq. 4
%   exit_update      end         value of a move from the not-safe into the safe zone: 'carry' on to the next not-safe state (or episode end) through the safe-zone moves, or 'end' with its reward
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
kb_meta(learning_rate, '1').
kb_meta(exit_update, end).
kb_meta(epsilon, 1.0).
kb_meta(max_steps, 600).
kb_meta(episodes, 500000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 464966).
kb_meta(training_collisions, 35034).
kb_meta(training_timeouts, 0).

% state 1: visited 309929 times, northeast 38781 times with mean reward -2.9427
%   Q: north 4.263659, northeast 11.331971, east 4.263659, southeast 5.040707, south 6.711897, southwest 1.000000, west 1.000000, northwest 1.000000
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1)],
     robot(action, northeast), 0.1322).

% state 2: visited 103240 times, east 12943 times with mean reward 1.8126
%   Q: north 12.300813, northeast -4.000000, east 17.000904, southeast 16.667671, south 14.300813, southwest 14.300813, west -4.000000, northwest 12.300813
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2)],
     robot(action, east), 0.7266).

% state 3: visited 13616 times, east 1660 times with mean reward 1.9072
%   Q: north 1.000000, northeast 1.000000, east 20.759119, southeast 15.683207, south 16.759119, southwest 16.683207, west 15.476361, northwest 17.683207
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3)],
     robot(action, east), 0.7384).

% state 4: visited 166848 times, northwest 20707 times with mean reward -0.1033
%   Q: north 1.000000, northeast 1.000000, east 13.050659, southeast 12.028897, south 13.834066, southwest 14.050659, west 14.593406, northwest 14.834066
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, northwest), 0.4871).

% state 5: visited 103483 times, west 12979 times with mean reward 1.8216
%   Q: north 17.045806, northeast -4.000000, east 18.045806, southeast 19.045806, south 19.045806, southwest 19.045806, west 22.273118, northwest 17.045806
rule(rule_5, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, west), 0.7277).

% state 6: visited 316420 times, southwest 39781 times with mean reward -0.8662
%   Q: north 4.045668, northeast 6.045668, east 6.045668, southeast 1.000000, south 6.045668, southwest 7.828520, west -4.000000, northwest 4.045668
rule(rule_6, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2)],
     robot(action, southwest), 0.3917).

% state 7: visited 169113 times, north 21104 times with mean reward 1.7856
%   Q: north 17.825512, northeast 1.000000, east 14.583902, southeast 14.042961, south 13.825512, southwest -4.000000, west 13.042961, northwest 17.583902
rule(rule_7, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.7232).

% state 8: visited 13545 times, west 1673 times with mean reward 1.8840
%   Q: north 1.000000, northeast 14.619732, east 16.572182, southeast 16.635758, south -4.000000, southwest 16.822420, west 20.706397, northwest 20.706397
rule(rule_8, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4)],
     robot(action, west), 0.7355).

% state 9: visited 12429 times, west 1579 times with mean reward 1.8784
%   Q: north 16.035883, northeast 16.039871, east 16.039871, southeast 1.000000, south 20.035883, southwest 1.000000, west 20.039871, northwest 17.070802
rule(rule_9, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1)],
     robot(action, west), 0.7348).

% state 10: visited 167153 times, south 20978 times with mean reward 1.7869
%   Q: north 13.635932, northeast 1.000000, east 1.000000, southeast 14.635932, south 17.373257, southwest 12.635932, west 12.635932, northwest -4.000000
rule(rule_10, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.7234).

% state 11: visited 319494 times, west 40078 times with mean reward -2.7807
%   Q: north 17.017163, northeast 17.019070, east 1.000000, southeast 1.000000, south 16.015447, southwest 10.057320, west 20.021189, northwest 20.021189
rule(rule_11, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3)],
     robot(action, west), 0.1524).

% state 12: visited 104207 times, north 13038 times with mean reward -0.3925
%   Q: north 17.010135, northeast -4.000000, east 16.010135, southeast 12.313902, south 12.313902, southwest 15.008209, west 3.263204, northwest 10.982512
rule(rule_12, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4)],
     robot(action, north), 0.4509).

% state 13: visited 169622 times, south 21393 times with mean reward 1.7766
%   Q: north 13.558067, northeast 13.558067, east 12.558067, southeast 12.286741, south 17.286741, southwest 13.985268, west 13.985268, northwest 12.650298
rule(rule_13, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.7221).

% state 14: visited 13545 times, east 1688 times with mean reward 1.8851
%   Q: north 17.608123, northeast 17.985337, east 21.786803, southeast 21.608123, south 1.000000, southwest 16.786803, west 17.608123, northwest 17.786803
rule(rule_14, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2)],
     robot(action, east), 0.7356).

% state 15: visited 97432 times, northwest 11980 times with mean reward -0.8818
%   Q: north 15.304303, northeast 1.000000, east 1.000000, southeast 13.304303, south 12.415490, southwest 13.473873, west 14.304303, northwest 15.473873
rule(rule_15, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3)],
     robot(action, northwest), 0.3898).

% state 16: visited 315899 times, south 39507 times with mean reward -2.7496
%   Q: north 1.403560, northeast -4.000000, east -0.596440, southeast 12.558067, south 17.286741, southwest 1.403560, west 14.558067, northwest 1.000000
rule(rule_16, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4)],
     robot(action, south), 0.1563).

% safe zone: 24973266 moves towards the target, mean reward 0.0622
rule(rule_17, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.5078).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_18, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_19, [robot(zone, collision)],
     robot(action, stop), 1.0000).
