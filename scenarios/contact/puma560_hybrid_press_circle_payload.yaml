# Issue 23, item 5: puma560_hybrid_press_circle.yaml (the 20 N press and 0.1 m circle, K_e = 1e5
# N/m) with a 2 kg payload added to link 6 at 3.5 s, halfway round the circle. Nothing else differs
# (tests/sim/contact_scenarios_test.cpp). The gravity compensation, at the parameters of t = 0 with
# P = 0, does not know the payload: its 19.6 N weight acts along z, which is under force control,
# and the force integral takes it up.
# Claim (racsim at 768134e, this file): completed; the contact is never lost before the lift-off.
# Mean force (force error RMS / max): before the step, [2.5, 3.5) s, 21.97 N (3.91 / 11.4 N); on
# [3.5, 3.7) s 23.06 N (3.41 / 7.0 N); after it, [3.7, 5) s, 19.17 N (4.71 / 14.2 N). The tool
# within 8.4 mm of its x-y path (error/tool_p). After 5 s z is in motion control, whose PD alone
# carries the extra weight, so the lift-off comes at 5.73 s instead of 5.03 s. max |u| = (54, 60,
# 20, 7.4, 4.7, 1.9) N*m, below the PUMA's peaks (the expect below).
# Command: racsim run scenarios/contact/puma560_hybrid_press_circle_payload.yaml -o payload.h5
#          scripts/contact_stats.py payload.h5 --target 20 --window 2.5 3.5   # and 3.5 3.7, 3.7 5
name: puma560_hybrid_press_circle_payload
description: PUMA 560, the 20 N press and 0.1 m circle (K_e = 1e5 N/m) with a 2 kg payload on link 6 at 3.5 s, halfway round the circle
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
events:
  - {t: 3.5, param: link6.m, add: 2}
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
  # The contact holds through the payload step: racsim 4.20 N RMS, 1 loss (the lift-off).
  force_error_rms: {below: 5.0}
  contact_losses: {below: 1.5}
