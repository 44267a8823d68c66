% qlkb knowledge base: task goto_ball, 50000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 50000 --seed 1 --out FILE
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
%   episodes         50000       training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 46541 victories, 3459 collisions, 0 timeouts;
% 236016 not-safe moves (learned), 2499224 safe moves.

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
kb_meta(episodes, 50000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 46541).
kb_meta(training_collisions, 3459).
kb_meta(training_timeouts, 0).

% state 1: visited 29080 times, southeast 3549 times with mean reward -0.8397
%   Q: north -3.656428, northeast -3.686782, east -3.943367, southeast -2.213231, south -2.467665, southwest -2.502697, west -2.548136, northwest -2.303010
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1)],
     robot(action, southeast), 0.3950).

% state 2: visited 10086 times, east 1279 times with mean reward 1.8045
%   Q: north 3.812134, northeast 4.793633, east 7.688483, southeast 6.152690, south 5.583881, southwest 4.719984, west 3.066952, northwest 2.699940
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2)],
     robot(action, east), 0.7256).

% state 3: visited 1317 times, north 180 times with mean reward 1.9000
%   Q: north 8.645544, northeast 8.081938, east 8.511618, southeast 5.853546, south 4.865552, southwest 4.493849, west 4.389575, northwest 5.782491
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3)],
     robot(action, north), 0.7375).

% state 4: visited 16341 times, north 2067 times with mean reward 1.7755
%   Q: north 7.274926, northeast 4.355415, east 3.144885, southeast 2.353711, south 2.892014, southwest 4.316532, west 5.371034, northwest 5.321788
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, north), 0.7219).

% state 5: visited 10114 times, west 1256 times with mean reward 1.8240
%   Q: north 4.157768, northeast 3.139241, east 3.164717, southeast 4.869706, south 5.909635, southwest 6.541153, west 8.001589, northwest 5.179868
rule(rule_5, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, west), 0.7280).

% state 6: visited 31704 times, northeast 3981 times with mean reward -0.9842
%   Q: north -3.918244, northeast -2.509505, east -2.718186, southeast -2.705587, south -2.719298, southwest -2.595864, west -4.184229, northwest -4.010491
rule(rule_6, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2)],
     robot(action, northeast), 0.3770).

% state 7: visited 17139 times, north 2148 times with mean reward 1.8115
%   Q: north 7.949500, northeast 6.046943, east 5.997994, southeast 4.836190, south 3.498170, southwest 2.861714, west 3.920209, northwest 4.943681
rule(rule_7, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.7264).

% state 8: visited 1018 times, west 131 times with mean reward 1.9466
%   Q: north 9.882683, northeast 7.358945, east 5.894793, southeast 5.039730, south 6.131297, southwest 7.516923, west 10.070162, northwest 8.930693
rule(rule_8, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4)],
     robot(action, west), 0.7433).

% state 9: visited 1077 times, west 139 times with mean reward 1.8777
%   Q: north 3.907902, northeast 4.394574, east 4.457189, southeast 6.143568, south 7.922407, southwest 8.109723, west 8.471226, northwest 5.260325
rule(rule_9, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1)],
     robot(action, west), 0.7347).

% state 10: visited 15075 times, south 1875 times with mean reward 1.7973
%   Q: north 3.659832, northeast 4.932420, east 6.252062, southeast 6.173997, south 8.158110, southwest 5.469804, west 4.010451, northwest 3.095279
rule(rule_10, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.7247).

% state 11: visited 32082 times, northwest 4010 times with mean reward -0.8110
%   Q: north -2.552251, northeast -2.522909, east -2.562052, southeast -2.545373, south -3.814336, southwest -3.874336, west -4.126542, northwest -2.335921
rule(rule_11, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3)],
     robot(action, northwest), 0.3986).

% state 12: visited 10526 times, west 1345 times with mean reward 1.8409
%   Q: north 5.521153, northeast 4.491191, east 3.024752, southeast 2.643161, south 3.561368, southwest 4.484730, west 7.622363, northwest 6.125109
rule(rule_12, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4)],
     robot(action, west), 0.7301).

% state 13: visited 17046 times, south 2085 times with mean reward 1.7631
%   Q: north 3.557054, northeast 3.165116, east 4.029210, southeast 5.266885, south 7.940637, southwest 5.955876, west 6.133960, northwest 5.112189
rule(rule_13, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.7204).

% state 14: visited 1364 times, east 178 times with mean reward 1.8933
%   Q: north 6.106792, northeast 7.734735, east 10.256138, southeast 9.666781, south 9.972026, southwest 7.584441, west 6.077764, northwest 6.086805
rule(rule_14, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2)],
     robot(action, east), 0.7367).

% state 15: visited 9386 times, east 1156 times with mean reward 1.8097
%   Q: north 4.739440, northeast 5.606036, east 6.800080, southeast 3.899917, south 2.897665, southwest 2.157541, west 2.216561, northwest 3.833899
rule(rule_15, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3)],
     robot(action, east), 0.7262).

% state 16: visited 32661 times, northeast 4226 times with mean reward -0.7882
%   Q: north -2.239764, northeast -1.997786, east -3.851460, southeast -3.584756, south -3.536620, southwest -2.050351, west -2.207437, northwest -2.158255
rule(rule_16, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4)],
     robot(action, northeast), 0.4015).

% safe zone: 2499224 moves towards the target, mean reward 0.0624
rule(rule_17, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.5078).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_18, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_19, [robot(zone, collision)],
     robot(action, stop), 1.0000).
