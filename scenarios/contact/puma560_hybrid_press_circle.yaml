# Issue 23, item 5: the 6-DOF PUMA 560 (SPEC 9, drives on) approaches a table, presses on it with
# 20 N along the normal, traces a circle of 0.1 m diameter on the surface at 0.2 m/s, and lifts off,
# under hybrid position/force control (docs/force_control.md): the tool's x, y and orientation in
# motion control (F = Kp e_x + Kd e_v per direction), its z under force control from 2 s to 5 s
# (F = F_d + Ki int e_F - Kd v, F_d = -20 N: pressing down), u = J^T F + g(q).
#
# Table: z = 0.60 m, K_e = 1e5 N/m, B_e = 100 N*s/m, mu = 0.2 (scenarios/contact/puma560_press.yaml's
# table, lowered). Tool: 10 cm along link 6's z, its axes held as at qn = (0, pi/4, pi, 0, pi/4, 0).
# Task path (task_trajectory): from the tool's pose at qn (57.6 mm above the table) a quintic to
# 1 mm above the surface at (0.65, -0.15) by 2 s; at 2 s z turns to force control and the tool
# descends on its own damping (20 N / Kd = 5 cm/s) to the table; the circle, centre (0.60, -0.15),
# radius 0.05 m, at a constant 0.2 m/s from 3 s (the speed jumps at its ends); at 5 s z returns to
# motion control, whose reference 1 mm above the surface lifts the tool off; a quintic back up.
# F/T sensor at 1 ms, no delay, 0.2 N noise, 100 Hz low-pass, in the tool's axes.
#
# Gains. Taking the arm as 10 kg along z (an assumption, not computed) with the force block's
# Kd = 400 N*s/m of active damping, the closed form (analysis/force_loop.h, Kf = 0: m = 10, b = 400,
# K_e = 1e5, B_e = 100, T = 1 ms, one sample of delay) puts the integral loop's critical gain at
# 48.7 1/s on this table. The PUMA's joint friction is as large as the press
# (|G| Tc at joints 2 and 3: ~35 N at the tool, flipping sign when a joint reverses on the circle):
# with Ki = 10 alone the tool leaves the table twice on the circle; Kf = 2 (three times the force
# error's share of the command) and Ki = 20 keep it on.
# Claim (tests/sim/force_control_test.cpp): touch at 2.04 s with an impact peak of 46 N; the static
# press at 20 N within 1 N (the integral removes the friction's offset; racsim: 20.17 N); no contact
# loss from 2.5 s to the lift-off, which is the run's one loss, at 5.03 s. racsim also finds: the
# force error 4.3 N RMS and 14 N at most on [2.5, 5) s, the tool within 8.3 mm of its x-y path (the
# circle's speed jump at 3 s, then the friction), max |u| = (54, 47, 16, 7.3, 4.7, 1.9) N*m
# (scripts/contact_stats.py out.h5 --target 20 --window 2.5 5 --static 2.5 3 --impact 2 2.5).
name: puma560_hybrid_press_circle
description: PUMA 560, hybrid position/force control, 20 N press and a 0.1 m circle at 0.2 m/s on a table (K_e = 1e5 N/m)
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
    - {type: circle, t0: 3, t1: 4.570796326794897, centre: [0.60, -0.15, 0.601], radius: 0.05, normal: [0, 0, 1],
       speed: 0.2}
    - {type: quintic, t0: 5.5, t1: 7, to: {xyz: [0.69630315, -0.15005, 0.65764573], rpy: [0, 1.5707963267948966, 0]}}
environment:
  plane: {point: [0.6, -0.15, 0.60], normal: [0, 0, 1], K_e: 1e5, B_e: 100, mu: 0.2, slip_velocity: 0.001}
ft_sensor: {period: 0.001, delay_samples: 0, noise: {type: gaussian, force: 0.2, torque: 0.005}, cutoff: 100, frame: tool}
controller:
  scheme: hybrid
  tasks:
    feedback: {period: 0.001, delay_samples: 1}
  task_space:
    motion: [1, 1, 1, 1, 1, 1]
    phases:
      - {t: 2, motion: [1, 1, 0, 1, 1, 1]}
      - {t: 5, motion: [1, 1, 1, 1, 1, 1]}
  task_motion:
    Kp: [10000, 10000, 10000, 200, 200, 200]
    Kd: [400, 400, 400, 8, 8, 8]
  force:
    F_d: [0, 0, -20, 0, 0, 0]
    Kf: 2
    Ki: 20
    Kd: [0, 0, 400, 0, 0, 0]
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_u: {below: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # the PUMA 560's peak joint torques
  # The contact (sim/metrics.h, t >= 0 with the impact): racsim 4.18 N RMS, peak 47.1 N, 1 loss (the lift-off).
  force_error_rms: {below: 5.0}
  impact_peak: {below: 55}
  contact_losses: {below: 1.5}
