# Issue 23, item 5: puma560_hybrid_press_circle.yaml (the PUMA 560 presses 20 N on a table, traces a
# 0.1 m circle at 0.2 m/s, lifts off; hybrid position/force control) on a soft table, K_e = 1e4 N/m,
# with the force gains tuned for 1e5 (Kf = 2, Ki = 20, Kd = 400). Nothing else differs from that
# file (tests/sim/contact_scenarios_test.cpp checks it: racsim cannot share a base between files).
# The closed form of analysis/force_loop.h (integral action alone, m = 10 kg, b = 400 N*s/m,
# B_e = 100 N*s/m, T = 1 ms, one sample of delay: the assumptions of the 1e5 file's header) puts the
# critical Ki at 83.4 1/s on this table (48.7 on 1e5): Ki = 20 is well inside. The fixed gains do
# about as well here as on 1e5 (force error 4.41 against 4.29 N RMS): the error is the joints'
# friction that the integral has to follow, not the table.
# Claim (racsim at 768134e, this file): completed; touch at 2.035 s, impact peak 22.7 N; static
# press 20.31 N; force error on the circle 4.41 N RMS, 15.1 N at most; no contact loss before the
# lift-off, which comes at 5.70 s (the tool sits 2 mm deep at 20 N, so z's motion loop takes
# longer to lift it than on 1e5, 5.03 s). max |u| = (54, 51, 16, 7.3, 4.2, 1.9) N*m, below the PUMA's
# peak torques (the expect below). With the stiffness estimate: puma560_hybrid_press_circle_ke1e4_estimate.yaml.
# Command: racsim run scenarios/contact/puma560_hybrid_press_circle_ke1e4.yaml -o puma560_hybrid_press_circle_ke1e4.h5
#          scripts/contact_stats.py puma560_hybrid_press_circle_ke1e4.h5 --target 20 --window 2.5 5 --static 2.5 3 --impact 2 2.5
# (the impact peak on [2, 2.5) s, the static press on [2.5, 3) s, the force error and the losses on
# [2.5, 5) s, from plant/contact_force and plant/in_contact).
name: puma560_hybrid_press_circle_ke1e4
description: PUMA 560, the 20 N press and 0.1 m circle of puma560_hybrid_press_circle.yaml on a soft table (K_e = 1e4 N/m), the gains tuned for 1e5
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
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_u: {below: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # the PUMA 560's peak joint torques
  # Sluggish fixed gains on the soft table: racsim 4.15 N RMS (the estimate's file: 1.13), 1 loss (the lift-off).
  force_error_rms: {above: 3.0}
  contact_losses: {below: 1.5}
