% qlkb knowledge base: task goto_ball, 2000000 episodes, seed 1
% Written by qlkb 0.1.0; made again, byte for byte, by:
%     qlkb train --episodes 2000000 --seed 1 --rings 2 --motion --train-obstacles 8 --train-moving 4 --train-speed-max 0.45 --out FILE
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
%   epsilon          1.0         exploration in the not-safe zone: probability of a uniformly random move, else greedy
%   max_steps        600         episode step cap
%   rings            2           equal distance rings of the closest obstacle inside the not-safe band, 1..3 (1: the paper, no ring condition)
%   motion           True        the state tells whether the closest obstacle is approaching, receding or static
%   train_obstacles  8           obstacles in each training episode, 1..32
%   train_moving     4           how many of the training obstacles move (straight, bouncing off the walls)
%   train_speed_max  0.45        fastest moving training obstacle (m/s)
%   episodes         2000000     training episodes
%   seed             1           random seed; same seed, same bytes
%
% Training: 1195369 victories, 804628 collisions, 3 timeouts;
% 38129291 not-safe moves (learned), 73467271 safe moves.
%
% Abstraction: 4 quadrants, 2 rings (near, far), motion (approaching, receding, static): 96 not-safe states.
% Least-visited state: 80, 31236 updates; 0 states never visited.
% Rules: 96 not-safe states merged into 50 rules that decide exactly
% as the per-state table (each state is matched by exactly one rule), plus the 3 zone
% rules: 99 rules before merging, 53 after. A merged rule's CF
% is the normalised mean reward of its action over all its states' visits.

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
kb_meta(rings, 2).
kb_meta(motion, true).
kb_meta(train_obstacles, 8).
kb_meta(train_moving, 4).
kb_meta(train_speed_max, 0.45).
kb_meta(episodes, 2000000).
kb_meta(seed, 1).
kb_meta(qlkb_version, '0.1.0').
kb_meta(training_victories, 1195369).
kb_meta(training_collisions, 804628).
kb_meta(training_timeouts, 3).
kb_meta(states, 96).
kb_meta(rules_before_merging, 99).
kb_meta(rules_after_merging, 53).
kb_meta(least_visited_state, 80).
kb_meta(least_state_visits, 31236).
kb_meta(states_never_visited, 0).

% state 1: visited 234608 times, northwest 29630 times with mean reward -1.7637
rule(rule_1, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, northwest), 0.2795).

% state 2: visited 72048 times, southeast 8969 times with mean reward -0.1121
rule(rule_2, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, southeast), 0.4860).

% state 3: visited 946196 times, southeast 118829 times with mean reward -0.8570
rule(rule_3, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(ring, near), obstacle(motion, static)],
     robot(action, southeast), 0.3929).

% 3 states (4, 5, 6): visited 3602843 times, southwest 450223 times with mean reward -0.0837
rule(rule_4, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r1), obstacle(ring, far)],
     robot(action, southwest), 0.4895).

% 3 states (7, 8, 9): visited 517699 times, east 64494 times with mean reward 1.5917
rule(rule_5, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2), obstacle(ring, near)],
     robot(action, east), 0.6990).

% state 10: visited 146509 times, southeast 18287 times with mean reward 0.4385
rule(rule_6, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, southeast), 0.5548).

% state 11: visited 167690 times, east 20950 times with mean reward 1.4292
rule(rule_7, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, east), 0.6787).

% state 12: visited 858765 times, east 107600 times with mean reward 1.6595
rule(rule_8, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r2), obstacle(ring, far), obstacle(motion, static)],
     robot(action, east), 0.7074).

% 2 states (13, 16): visited 87284 times, northeast 11056 times with mean reward 1.5504
rule(rule_9, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(motion, approaching)],
     robot(action, northeast), 0.6938).

% state 14: visited 31522 times, east 3879 times with mean reward 1.9033
rule(rule_10, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, east), 0.7379).

% state 17: visited 58510 times, north 7373 times with mean reward 1.4995
rule(rule_11, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, north), 0.6874).

% 2 states (15, 18): visited 223870 times, east 27975 times with mean reward 1.7666
rule(rule_12, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r3), obstacle(motion, static)],
     robot(action, east), 0.7208).

% 6 states (19, 20, 21, 22, 23, 24): visited 2569406 times, north 322038 times with mean reward 1.5154
rule(rule_13, [robot(zone, not_safe), target(quadrant, r1), obstacle(quadrant, r4)],
     robot(action, north), 0.6894).

% 3 states (25, 26, 27): visited 524347 times, west 65469 times with mean reward 1.5891
rule(rule_14, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1), obstacle(ring, near)],
     robot(action, west), 0.6986).

% state 28: visited 146950 times, southwest 18380 times with mean reward 0.4267
rule(rule_15, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, southwest), 0.5533).

% state 29: visited 170526 times, west 21461 times with mean reward 1.4364
rule(rule_16, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, west), 0.6796).

% state 30: visited 871124 times, west 108725 times with mean reward 1.6630
rule(rule_17, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r1), obstacle(ring, far), obstacle(motion, static)],
     robot(action, west), 0.7079).

% state 31: visited 236565 times, northeast 29408 times with mean reward -1.7670
rule(rule_18, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, northeast), 0.2791).

% state 32: visited 71460 times, southwest 8978 times with mean reward -0.1334
rule(rule_19, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, southwest), 0.4833).

% state 33: visited 946127 times, southwest 118800 times with mean reward -0.8614
rule(rule_20, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, near), obstacle(motion, static)],
     robot(action, southwest), 0.3923).

% 3 states (34, 35, 36): visited 3622280 times, southeast 453154 times with mean reward -0.0838
rule(rule_21, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r2), obstacle(ring, far)],
     robot(action, southeast), 0.4895).

% 6 states (37, 38, 39, 40, 41, 42): visited 2567189 times, north 320682 times with mean reward 1.5174
rule(rule_22, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r3)],
     robot(action, north), 0.6897).

% 2 states (43, 46): visited 86660 times, northwest 10796 times with mean reward 1.5372
rule(rule_23, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, approaching)],
     robot(action, northwest), 0.6922).

% 2 states (44, 47): visited 90133 times, west 11228 times with mean reward 1.6267
rule(rule_24, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, receding)],
     robot(action, west), 0.7033).

% 2 states (45, 48): visited 223932 times, west 27646 times with mean reward 1.7760
rule(rule_25, [robot(zone, not_safe), target(quadrant, r2), obstacle(quadrant, r4), obstacle(motion, static)],
     robot(action, west), 0.7220).

% 2 states (49, 52): visited 86231 times, southwest 10774 times with mean reward 1.5294
rule(rule_26, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, approaching)],
     robot(action, southwest), 0.6912).

% 2 states (50, 53): visited 88728 times, south 11224 times with mean reward 1.6192
rule(rule_27, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, receding)],
     robot(action, south), 0.7024).

% 2 states (51, 54): visited 228347 times, west 28561 times with mean reward 1.7573
rule(rule_28, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r1), obstacle(motion, static)],
     robot(action, west), 0.7197).

% 6 states (55, 56, 57, 58, 59, 60): visited 2558693 times, south 320348 times with mean reward 1.5149
rule(rule_29, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r2)],
     robot(action, south), 0.6894).

% state 61: visited 235474 times, southeast 29260 times with mean reward -1.7672
rule(rule_30, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, southeast), 0.2791).

% state 62: visited 70487 times, northwest 8794 times with mean reward -0.1047
rule(rule_31, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, northwest), 0.4869).

% state 63: visited 946683 times, northwest 118782 times with mean reward -0.8424
rule(rule_32, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(ring, near), obstacle(motion, static)],
     robot(action, northwest), 0.3947).

% 3 states (64, 65, 66): visited 3618708 times, northeast 451926 times with mean reward -0.0821
rule(rule_33, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r3), obstacle(ring, far)],
     robot(action, northeast), 0.4897).

% 3 states (67, 68, 69): visited 520158 times, west 64836 times with mean reward 1.5817
rule(rule_34, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4), obstacle(ring, near)],
     robot(action, west), 0.6977).

% state 70: visited 146989 times, northwest 18318 times with mean reward 0.4247
rule(rule_35, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, northwest), 0.5531).

% state 71: visited 169344 times, west 21147 times with mean reward 1.4223
rule(rule_36, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, west), 0.6778).

% state 72: visited 860631 times, west 108140 times with mean reward 1.6588
rule(rule_37, [robot(zone, not_safe), target(quadrant, r3), obstacle(quadrant, r4), obstacle(ring, far), obstacle(motion, static)],
     robot(action, west), 0.7074).

% 6 states (73, 74, 75, 76, 77, 78): visited 2551986 times, south 319684 times with mean reward 1.5141
rule(rule_38, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r1)],
     robot(action, south), 0.6893).

% 2 states (79, 82): visited 87609 times, southeast 11083 times with mean reward 1.5380
rule(rule_39, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(motion, approaching)],
     robot(action, southeast), 0.6923).

% state 80: visited 31236 times, south 3941 times with mean reward 1.8975
rule(rule_40, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, south), 0.7372).

% state 83: visited 57689 times, east 7156 times with mean reward 1.4788
rule(rule_41, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, east), 0.6848).

% 2 states (81, 84): visited 225403 times, east 28347 times with mean reward 1.7651
rule(rule_42, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r2), obstacle(motion, static)],
     robot(action, east), 0.7206).

% 3 states (85, 86, 87): visited 519823 times, east 65047 times with mean reward 1.5921
rule(rule_43, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3), obstacle(ring, near)],
     robot(action, east), 0.6990).

% state 88: visited 147553 times, northeast 18461 times with mean reward 0.4463
rule(rule_44, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3), obstacle(ring, far), obstacle(motion, approaching)],
     robot(action, northeast), 0.5558).

% state 89: visited 172961 times, east 21642 times with mean reward 1.4231
rule(rule_45, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3), obstacle(ring, far), obstacle(motion, receding)],
     robot(action, east), 0.6779).

% state 90: visited 856952 times, east 107653 times with mean reward 1.6610
rule(rule_46, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r3), obstacle(ring, far), obstacle(motion, static)],
     robot(action, east), 0.7076).

% state 91: visited 235295 times, southwest 29474 times with mean reward -1.7528
rule(rule_47, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle(ring, near), obstacle(motion, approaching)],
     robot(action, southwest), 0.2809).

% state 92: visited 72490 times, northeast 9104 times with mean reward -0.0969
rule(rule_48, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle(ring, near), obstacle(motion, receding)],
     robot(action, northeast), 0.4879).

% state 93: visited 946045 times, northeast 118166 times with mean reward -0.8537
rule(rule_49, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle(ring, near), obstacle(motion, static)],
     robot(action, northeast), 0.3933).

% 3 states (94, 95, 96): visited 3619533 times, northwest 452227 times with mean reward -0.0830
rule(rule_50, [robot(zone, not_safe), target(quadrant, r4), obstacle(quadrant, r4), obstacle(ring, far)],
     robot(action, northwest), 0.4896).

% safe zone: 73467271 moves towards the target, mean reward -0.0073
rule(rule_51, [robot(zone, safe), target(direction, X)],
     robot(action, X), 0.4991).

% victory zone (eq. 2): the goal is reached; certain by definition
rule(rule_52, [robot(zone, victory)],
     robot(action, success), 1.0000).

% collision zone (eq. 2): stop and tell the cognitive level; certain by definition
rule(rule_53, [robot(zone, collision)],
     robot(action, stop), 1.0000).
