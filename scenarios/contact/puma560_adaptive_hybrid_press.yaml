# Issue 23, items 4-6: the press and circle of puma560_hybrid_press_circle.yaml (its arm, tool, table
# position, sensor and phases: approach in motion control, z under force control from 2 s to 5 s
# pressing with 20 N, a circle of 0.1 m diameter, the lift-off) under the adaptive hybrid law
# (scheme adaptive_hybrid, docs/force_control.md): chapter 3's Slotine-Li (W x_bar with its
# adaptation, K1 y) on the motion directions (task_space.project: true, e and e' projected by
# P = J^+ S J), the force loop F = F_d + Kf e_F + Ki int e_F - Kd v on z, and the stiffness estimate.
# The ablation of docs/contact.md ("Ablation of the adaptive hybrid law") is of this file.
#
# What the blocks have to do:
# - the model: x_bar(0) is half of every true parameter (fraction_of_true 0.5), and a 2 kg payload on
#   link 6 at 3.5 s (halfway round the circle) that it is not told of;
# - the force loop's gains (Kf = 2, Ki = 20: puma560_hybrid_press_circle.yaml's) are designed for
#   K_ref = 1e5 N/m, but this table is ten times softer (K_e = 1e4 N/m: a rubber pad, 2 mm deep at
#   20 N). The loop gain is Ki K_e: fixed gains are ten times too slow here; the estimate K_hat
#   scales Kf and Ki by K_ref / K_hat.
# Gains: K1 and lambda of puma560_slotine_li.yaml (about 60 rad/s of velocity loop per joint),
# P = 50 normalized. Kd = 800 N*s/m on z, twice the hybrid file's: the tool descends on it at
# 20 N / Kd = 2.5 cm/s; on a table of 3e5 N/m (--set environment.plane.K_e=3e5) Kd = 400 gives an
# impact of 118 N, joint 5 at 27 N*m (over its 20.1 N*m peak) and a contact loss, Kd = 800 84 N,
# 16 N*m and none. The circle has the quintic scaling (at rest at both ends, 0.2 m/s on average,
# 0.375 m/s at most), not the hybrid file's constant 0.2 m/s: the speed jump at its start is a step
# in e' that K1 y and the adaptation take in full; with it (speed: 0.2) this law diverges at 3.07 s
# (|x_bar| > 1e4).
#
# racsim finds (racsim run scenarios/contact/puma560_adaptive_hybrid_press.yaml -o out.h5;
# scripts/contact_stats.py out.h5 --target 20 --window 2.5 5 --static 2.5 3 --impact 2 2.5):
# completed; touch at 2.019 s, impact peak 24.6 N; the static press 19.99 N on [2.5, 3) s; on
# [2.5, 5) s the force error 0.24 N RMS, 1.0 N at most, no contact loss (the run's one loss is the
# lift-off at 5.68 s: after 5 s the joint PD alone lifts the payload); the tool's x-y error 0.78 mm
# RMS, 1.65 mm at most (reference/tool_p - plant/tool_p); K_hat 6.2e3 N/m at 2.5 s, 8.9e3 at 3.5 s,
# 1.12e4 at 4.9 s; max |u| = (55, 82, 23, 2.3, 10, 1.4) N*m, within the PUMA's peaks.
# The ablation (scripts/ablate_contact.py, docs/contact.md): without the estimate the force error
# RMS is 1.26 N (5.2 x), without the projection 0.96 N (4.0 x), without the adaptation the x-y error
# 1.66 mm RMS (2.1 x); tests/design/contact_ablation_test.cpp checks these with margins (3 x, 2.5 x,
# 1.5 x) and that the estimate's margin fails on the table the gains were tuned for (1e5 N/m).
# Adaptation gain: P = 20 completes (0.22 N, 1.08 mm), P = 100 diverges at 2.93 s (|x_bar| > 1e4).
name: puma560_adaptive_hybrid_press
description: PUMA 560, adaptive hybrid law (Slotine-Li on the motion directions, force loop, stiffness estimate), 20 N press and a 0.1 m circle on a soft table (K_e = 1e4 N/m, gains for 1e5), half the parameters known, a 2 kg payload at 3.5 s
duration: 8
plant:
  type: serial
  convention: standard
  g0: 9.81
  # [d, a, alpha] per joint (m, m, rad)
  dh:
    - [0.672,   0,      1.5707963267948966]
    - [0,       0.4318, 0]
    - [0.15005, 0.0203, -1.5707963267948966]
    - [0.4318,  0,      1.5707963267948966]
    - [0,       0,      -1.5707963267948966]
    - [0,       0,      0]
  # mass (kg), centre of mass in the link's frame (m), inertia about it (xx, yy, zz, xy, yz, xz; kg m^2)
  links:
    - {m: 0,    r: [0, 0, 0],                 I: [0, 0.35, 0, 0, 0, 0]}
    - {m: 17.4, r: [-0.3638, 0.006, 0.2275],  I: [0.13, 0.524, 0.539, 0, 0, 0]}
    - {m: 4.8,  r: [-0.0203, -0.0141, 0.070], I: [0.066, 0.086, 0.0125, 0, 0, 0]}
    - {m: 0.82, r: [0, 0.019, 0],             I: [1.8e-3, 1.3e-3, 1.8e-3, 0, 0, 0]}
    - {m: 0.34, r: [0, 0, 0],                 I: [0.3e-3, 0.4e-3, 0.3e-3, 0, 0, 0]}
    - {m: 0.09, r: [0, 0, 0.032],             I: [0.15e-3, 0.15e-3, 0.04e-3, 0, 0, 0]}
  drives:
    Jm: [200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6]
    G: [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686]
    B: [1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6]
    Tc_pos: [0.395, 0.126, 0.132, 11.2e-3, 9.26e-3, 3.96e-3]
    Tc_neg: [-0.435, -0.071, -0.105, -16.9e-3, -14.5e-3, -10.5e-3]
  tool: {link: link6, xyz: [0, 0, 0.1], rpy: [0, 0, 0]}
task_trajectory:
  ik: {sigma_min: 0.05, q_seed: [0, 0.7853981633974483, 3.141592653589793, 0, 0.7853981633974483, 0]}
  segments:
    - {type: hold, t0: 0, t1: 0.5, pose: {xyz: [0.69630315, -0.15005, 0.65764573], rpy: [0, 1.5707963267948966, 0]}}
    - {type: quintic, t0: 0.5, t1: 2, to: {xyz: [0.65, -0.15, 0.601], rpy: [0, 1.5707963267948966, 0]}}
    # normal z: u = base x, so the start (angle 0) is the centre + 5 cm along x
    # one turn with the quintic scaling (at rest at both ends): 0.2 m/s on average, 0.375 m/s at most
    - {type: circle, t0: 3, t1: 4.570796326794897, centre: [0.60, -0.15, 0.601], radius: 0.05, normal: [0, 0, 1],
       angle: 6.283185307179586, scaling: quintic}
    - {type: quintic, t0: 5.5, t1: 7, to: {xyz: [0.69630315, -0.15005, 0.65764573], rpy: [0, 1.5707963267948966, 0]}}
environment:
  plane: {point: [0.6, -0.15, 0.60], normal: [0, 0, 1], K_e: 1e4, B_e: 100, mu: 0.2, slip_velocity: 0.001}
ft_sensor: {period: 0.001, delay_samples: 0, noise: {type: gaussian, force: 0.2, torque: 0.005}, cutoff: 100, frame: tool}
controller:
  scheme: adaptive_hybrid
  lambda: 20
  tasks:
    feedback: {period: 0.001, delay_samples: 1}
  feedforward: {regressor: base, x0: {fraction_of_true: [0.5]}}
  adaptation: {P: 50, normalize: true}
  feedback:
    K1: [240, 400, 90, 12, 10, 12]
  task_space:
    motion: [1, 1, 1, 1, 1, 1]
    phases:
      - {t: 2, motion: [1, 1, 0, 1, 1, 1]}
      - {t: 5, motion: [1, 1, 1, 1, 1, 1]}
  force:
    F_d: [0, 0, -20, 0, 0, 0]
    Kf: 2
    Ki: 20
    Kd: [0, 0, 800, 0, 0, 0]
    stiffness: {K_ref: 1e5}
events:  # a 2 kg payload at link 6's centre of mass, halfway round the circle: the model is not told
  - {t: 3.5, param: link6.m, add: 2}
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_u: {below: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # the PUMA 560's peak joint torques
  # The contact (sim/metrics.h, t >= 0 with the impact): racsim 0.78 N RMS, 1 loss (the lift-off).
  force_error_rms: {below: 1.0}
  contact_losses: {below: 1.5}
