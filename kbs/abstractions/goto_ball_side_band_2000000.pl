% qlkb knowledge base: task goto_ball, 2000000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 2000000 --seed 1 --epsilon 0.5 --side --train-obstacles 12 --train-moving 6 --train-speed-max 0.45 --collision-band learn --out FILE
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
%   epsilon          0.5         exploration in the not-safe zone: probability of a uniformly random move, else greedy
%   max_steps        600         episode step cap
%   side             True        the state tells on which side of the goal's direction the closest obstacle lies: left (counter-clockwise of it, or on its line) or right
%   train_obstacles  12          obstacles in each training episode, 1..32
%   train_moving     6           how many of the training obstacles move (straight, bouncing off the walls)
%   train_speed_max  0.45        fastest moving training obstacle (m/s)
%   collision_band   learn       the collision zone: 'stop' (rule 19, training episodes end there: the paper) or 'learn' (episodes end on contact, the band's states are learned as rules)
%   episodes         2000000     training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 1766424 victories, 233539 collisions, 37 timeouts;
% 46650204 not-safe moves (learned), 87075790 safe moves.
%
% Abstraction: 4 quadrants, the obstacle's side of the goal's direction (left, right): 32 states, in the not-safe zone
% and in the collision band (learned: Q-table rows N+1..2N are the band's states).
% Least-visited row: 4, 0 updates; 16 rows never visited.
% Rules: the 32 not-safe states merged into 24 rules and the 32 band states
% into 4 rules, each deciding exactly as the per-state table, plus the safe and victory
% rules: 66 rules before merging, 30 after. A merged rule's CF is the normalised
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
kb_meta(rad_nz, 0.5).
kb_meta(task, goto_ball).
kb_meta(gamma, 0.9).
kb_meta(learning_rate, '1/n').
kb_meta(exit_update, carry).
kb_meta(epsilon, 0.5).
kb_meta(max_steps, 600).
kb_meta(side, true).
kb_meta(train_obstacles, 12).
kb_meta(train_moving, 6).
kb_meta(train_speed_max, 0.45).
kb_meta(collision_band, learn).
kb_meta(episodes, 2000000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 1766424).
kb_meta(training_collisions, 233539).
kb_meta(training_timeouts, 37).
kb_meta(states, 32).
kb_meta(rules_before_merging, 66).
kb_meta(rules_after_merging, 30).
kb_meta(least_visited_state, 4).
kb_meta(least_state_visits, 0).
kb_meta(states_never_visited, 16).

% state 1: visited 2909751 times, southeast 1635839 times with mean reward 0.0974
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(side, left)],
     robot(action, southeast), 0.5122).

% state 2: visited 1691381 times, northwest 951654 times with mean reward 0.0603
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(side, right)],
     robot(action, northwest), 0.5075).

% 2 states (3, 4): visited 2767355 times, east 1555760 times with mean reward 1.0775
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2)],
     robot(action, east), 0.6347).

% state 5: visited 253715 times, north 142173 times with mean reward 1.1416
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(side, left)],
     robot(action, north), 0.6427).

% state 6: visited 390490 times, northeast 219007 times with mean reward 1.3282
rule(rule_5, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(side, right)],
     robot(action, northeast), 0.6660).

% 2 states (7, 8): visited 3149663 times, north 1770580 times with mean reward 1.0107
rule(rule_6, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, north), 0.6263).

% 2 states (9, 10): visited 2716477 times, west 1528637 times with mean reward 1.0736
rule(rule_7, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1)],
     robot(action, west), 0.6342).

% state 11: visited 1701777 times, northeast 956265 times with mean reward 0.0705
rule(rule_8, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(side, left)],
     robot(action, northeast), 0.5088).

% state 12: visited 2881600 times, southwest 1617439 times with mean reward 0.0901
rule(rule_9, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(side, right)],
     robot(action, southwest), 0.5113).

% 2 states (13, 14): visited 3168870 times, north 1781939 times with mean reward 1.0178
rule(rule_10, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.6272).

% state 15: visited 431343 times, west 241908 times with mean reward 1.1362
rule(rule_11, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle(side, left)],
     robot(action, west), 0.6420).

% state 16: visited 258414 times, northwest 143443 times with mean reward 1.4302
rule(rule_12, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle(side, right)],
     robot(action, northwest), 0.6788).

% state 17: visited 306536 times, south 172376 times with mean reward 1.1660
rule(rule_13, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle(side, left)],
     robot(action, south), 0.6457).

% state 18: visited 491476 times, west 275613 times with mean reward 1.1814
rule(rule_14, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle(side, right)],
     robot(action, west), 0.6477).

% 2 states (19, 20): visited 3145125 times, south 1769508 times with mean reward 1.0134
rule(rule_15, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.6267).

% state 21: visited 2873341 times, northwest 1616514 times with mean reward 0.0888
rule(rule_16, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(side, left)],
     robot(action, northwest), 0.5111).

% state 22: visited 1685150 times, southeast 946373 times with mean reward 0.0620
rule(rule_17, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(side, right)],
     robot(action, southeast), 0.5077).

% 2 states (23, 24): visited 2737919 times, west 1538358 times with mean reward 1.0741
rule(rule_18, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4)],
     robot(action, west), 0.6343).

% 2 states (25, 26): visited 3155163 times, south 1775175 times with mean reward 1.0135
rule(rule_19, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.6267).

% state 27: visited 489814 times, east 267025 times with mean reward 1.1771
rule(rule_20, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(side, left)],
     robot(action, east), 0.6471).

% state 28: visited 302232 times, south 168262 times with mean reward 1.1826
rule(rule_21, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(side, right)],
     robot(action, south), 0.6478).

% 2 states (29, 30): visited 2757236 times, east 1551665 times with mean reward 1.0834
rule(rule_22, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3)],
     robot(action, east), 0.6354).

% state 31: visited 1679310 times, southwest 943646 times with mean reward 0.0675
rule(rule_23, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle(side, left)],
     robot(action, southwest), 0.5084).

% state 32: visited 2903053 times, northeast 1630599 times with mean reward 0.0917
rule(rule_24, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle(side, right)],
     robot(action, northeast), 0.5115).

% 8 states (1, 2, 9, 10, 17, 18, 25, 26) in the collision band: visited 453350 times, southwest 254952 times with mean reward -0.3902
rule(rule_25, [robot(zone, collision), obstacle(quadrant, r1)],
     robot(action, southwest), 0.4512).

% 8 states (3, 4, 11, 12, 19, 20, 27, 28) in the collision band: visited 454936 times, southeast 255469 times with mean reward -0.3964
rule(rule_26, [robot(zone, collision), obstacle(quadrant, r2)],
     robot(action, southeast), 0.4505).

% 8 states (5, 6, 13, 14, 21, 22, 29, 30) in the collision band: visited 446524 times, northeast 249361 times with mean reward -0.3992
rule(rule_27, [robot(zone, collision), obstacle(quadrant, r3)],
     robot(action, northeast), 0.4501).

% 8 states (7, 8, 15, 16, 23, 24, 31, 32) in the collision band: visited 448201 times, northwest 244401 times with mean reward -0.3973
rule(rule_28, [robot(zone, collision), obstacle(quadrant, r4)],
     robot(action, northwest), 0.4503).

% safe zone: 87075790 moves towards the target, mean reward -0.0156
rule(rule_29, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.4980).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_30, [robot(zone, victory)],
     robot(action, success), 1.0000).
