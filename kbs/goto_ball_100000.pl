% qlkb knowledge base: task goto_ball, 100000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 100000 --seed 1 --out FILE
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
%   episodes         100000      training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 93013 victories, 6987 collisions, 0 timeouts;
% 477182 not-safe moves (learned), 4996623 safe moves.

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
kb_meta(episodes, 100000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 93013).
kb_meta(training_collisions, 6987).
kb_meta(training_timeouts, 0).

% state 1: visited 59579 times, southeast 7290 times with mean reward -0.8438
%   Q: north -3.730471, northeast -3.776331, east -4.014979, southeast -2.291150, south -2.572169, southwest -2.550195, west -2.601971, northwest -2.387130
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1)],
     robot(action, southeast), 0.3945).

% state 2: visited 19893 times, east 2561 times with mean reward 1.7970
%   Q: north 4.066428, northeast 4.991775, east 7.892995, southeast 6.334947, south 5.888893, southwest 4.856372, west 3.207202, northwest 3.005423
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2)],
     robot(action, east), 0.7246).

% state 3: visited 3000 times, north 374 times with mean reward 1.8690
%   Q: north 8.920489, northeast 8.578723, east 8.774903, southeast 6.219301, south 5.064696, southwest 4.721649, west 4.802796, northwest 6.123314
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3)],
     robot(action, north), 0.7336).

% state 4: visited 33764 times, north 4255 times with mean reward 1.7859
%   Q: north 7.560075, northeast 4.671110, east 3.476421, southeast 2.555246, south 3.142696, southwest 4.589011, west 5.640192, northwest 5.635851
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, north), 0.7232).

% state 5: visited 20357 times, west 2509 times with mean reward 1.8238
%   Q: north 4.244618, northeast 3.230649, east 3.235300, southeast 5.054647, south 6.130762, southwest 6.708360, west 8.185364, northwest 5.224386
rule(rule_5, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, west), 0.7280).

% state 6: visited 64090 times, northeast 7932 times with mean reward -1.0155
%   Q: north -3.926498, northeast -2.583997, east -2.804115, southeast -2.798142, south -2.823048, southwest -2.597780, west -4.278987, northwest -4.042640
rule(rule_6, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2)],
     robot(action, northeast), 0.3731).

% state 7: visited 35563 times, north 4476 times with mean reward 1.7998
%   Q: north 8.090138, northeast 6.193290, east 6.231571, southeast 4.993443, south 3.587964, southwest 2.979234, west 4.028032, northwest 5.121790
rule(rule_7, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.7250).

% state 8: visited 2348 times, west 293 times with mean reward 1.8942
%   Q: north 10.002919, northeast 7.439689, east 6.081434, southeast 5.468571, south 5.973548, southwest 7.326252, west 10.013794, northwest 9.458632
rule(rule_8, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4)],
     robot(action, west), 0.7368).

% state 9: visited 2166 times, west 266 times with mean reward 1.8647
%   Q: north 4.504625, northeast 4.008059, east 4.782866, southeast 5.948274, south 8.425753, southwest 8.400788, west 8.609735, northwest 5.533911
rule(rule_9, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1)],
     robot(action, west), 0.7331).

% state 10: visited 31153 times, south 3863 times with mean reward 1.8087
%   Q: north 3.749833, northeast 5.227043, east 6.461623, southeast 6.415342, south 8.420704, southwest 5.616832, west 4.254078, northwest 3.305162
rule(rule_10, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.7261).

% state 11: visited 64146 times, northwest 8026 times with mean reward -0.8145
%   Q: north -2.666153, northeast -2.633289, east -2.666902, southeast -2.555966, south -3.795636, southwest -3.906774, west -4.138682, northwest -2.391160
rule(rule_11, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3)],
     robot(action, northwest), 0.3982).

% state 12: visited 20962 times, west 2645 times with mean reward 1.8314
%   Q: north 5.805196, northeast 4.611578, east 3.214390, southeast 2.828953, south 3.753839, southwest 4.816799, west 7.896904, northwest 6.372838
rule(rule_12, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4)],
     robot(action, west), 0.7289).

% state 13: visited 34471 times, south 4250 times with mean reward 1.7746
%   Q: north 3.742252, northeast 3.246865, east 4.151597, southeast 5.487684, south 8.131483, southwest 6.181913, west 6.280093, northwest 5.168441
rule(rule_13, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.7218).

% state 14: visited 2562 times, east 322 times with mean reward 1.8913
%   Q: north 6.153449, northeast 7.635595, east 10.185117, southeast 9.657272, south 9.987982, southwest 7.239566, west 5.962793, northwest 5.879355
rule(rule_14, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2)],
     robot(action, east), 0.7364).

% state 15: visited 18904 times, east 2343 times with mean reward 1.7947
%   Q: north 5.069909, northeast 5.786488, east 7.083256, southeast 4.221773, south 3.203640, southwest 2.409791, west 2.451186, northwest 4.167087
rule(rule_15, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3)],
     robot(action, east), 0.7243).

% state 16: visited 64224 times, northeast 8170 times with mean reward -0.8168
%   Q: north -2.379330, northeast -2.152018, east -3.935523, southeast -3.705175, south -3.630037, southwest -2.233331, west -2.358146, northwest -2.316594
rule(rule_16, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4)],
     robot(action, northeast), 0.3979).

% safe zone: 4996623 moves towards the target, mean reward 0.0622
rule(rule_17, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.5078).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_18, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_19, [robot(zone, collision)],
     robot(action, stop), 1.0000).
