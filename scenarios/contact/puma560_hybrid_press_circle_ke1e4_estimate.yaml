# Issue 23, item 5: puma560_hybrid_press_circle_ke1e4.yaml (the 20 N press and 0.1 m circle of
# puma560_hybrid_press_circle.yaml on a soft table, K_e = 1e4 N/m) with the stiffness estimate
# (controller.force.stiffness: {K_ref: 1e5}; docs/force_control.md): the block estimates K_e along z
# in contact by recursive least squares and scales Kf and Ki by K_ref / K_hat: here about tenfold up,
# to Kf = 20 and Ki = 200. Nothing else differs (tests/sim/contact_scenarios_test.cpp).
# Claim (racsim at 768134e, this file): completed; touch at 2.035 s, impact peak 26.6 N; static
# press 20.00 N; force error on the circle 0.50 N RMS and 2.0 N at most (against 4.41 / 15.1 N
# without the estimate: the gains raised tenfold, the error down ninefold); no contact loss before
# the lift-off at 5.70 s; K_hat 7.0e3 N/m at 2.5 s, 1.03e4 by 4.9 s
# (controller/stiffness_estimate/K_hat). max |u| = (54, 51, 24, 7.3, 6.8, 1.9) N*m, below the peaks.
# Command: racsim run scenarios/contact/puma560_hybrid_press_circle_ke1e4_estimate.yaml -o puma560_hybrid_press_circle_ke1e4_estimate.h5
#          scripts/contact_stats.py puma560_hybrid_press_circle_ke1e4_estimate.h5 --target 20 --window 2.5 5 --static 2.5 3 --impact 2 2.5
# (the impact peak on [2, 2.5) s, the static press on [2.5, 3) s, the force error and the losses on
# [2.5, 5) s, from plant/contact_force and plant/in_contact).
name: puma560_hybrid_press_circle_ke1e4_estimate
description: PUMA 560, the 20 N press and 0.1 m circle on a soft table (K_e = 1e4 N/m), with the stiffness estimate scaling the force gains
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
  plane: {point: [0.6, -0.15, 0.60], normal: [0, 0, 1], K_e: 1e4, B_e: 100, mu: 0.2, slip_velocity: 0.001}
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
    stiffness: {K_ref: 1e5}
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_u: {below: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # the PUMA 560's peak joint torques
  # The estimate on the soft table: racsim 1.13 N RMS (fixed gains: 4.15), 1 loss (the lift-off).
  force_error_rms: {below: 1.5}
  contact_losses: {below: 1.5}
