# Issue 23, item 5: puma560_hybrid_press_circle.yaml (the 20 N press and 0.1 m circle) on a stiff
# table, K_e = 1e6 N/m, with the force gains tuned for 1e5. Nothing else differs
# (tests/sim/contact_scenarios_test.cpp). The result is a failure of fixed gains, kept as one: the
# tool chatters on the table through the whole circle. It is the proportional force gain Kf = 2
# that does it, not the integral: the closed form of analysis/force_loop.h (integral action alone,
# m = 10 kg, b = 400 N*s/m, B_e = 100 N*s/m, T = 1 ms, one sample of delay) puts the critical Ki at
# 51.7 1/s on 1e6, above the Ki = 20 used, and the same run with --set controller.force.Kf=0 keeps
# the contact on the circle (one loss, at 3.81 s; 6.9 N RMS), with Kf=0.2 it loses it three times,
# with Kf=1 88 times. Kf feeds the contact's resonance, sqrt(K_e/m) ~ 316 rad/s on 1e6 and damped at
# only (b + B_e)/(2 sqrt(K_e m)) ~ 0.08 (on 1e5: 100 rad/s, 0.25), through a period of delay.
# Claim (racsim at 768134e, this file): completed (the chatter is bounded: the contact is
# unilateral, so each bounce ends in free flight); touch at 2.035 s, impact peak 169.7 N; static
# press 20.11 N on average, but the force error on the circle is 45.2 N RMS and 213.5 N at most;
# 116 contact losses before the lift-off, the tool leaving the table every ~23 ms. The joint
# torques exceed the PUMA's peaks: max |u| = (56, 203, 75, 6.9, 23, 2.0) N*m, joints 2 and 5 above
# 186.4 and 20.1 N*m; and the input's high-frequency power hf_u of joint 2 is 1.5e5 (N*m)^2/s,
# 420 times the 1e5 run's 360 (joints 3 and 5: 550 and 660 times; /metrics/hf_u of the run file),
# and rms_u = (16, 40, 16, 0.76, 4.5, 0.37) N*m, joints 3 and 5 twice and three times the 1e5 run's.
# The expect below states the peaks and rms_u (hf_u is not an expect key). The estimate mends most of it:
# puma560_hybrid_press_circle_ke1e6_estimate.yaml.
# Command: racsim run scenarios/contact/puma560_hybrid_press_circle_ke1e6.yaml -o puma560_hybrid_press_circle_ke1e6.h5
#          scripts/contact_stats.py puma560_hybrid_press_circle_ke1e6.h5 --target 20 --window 2.5 5 --static 2.5 3 --impact 2 2.5
# (the impact peak on [2, 2.5) s, the static press on [2.5, 3) s, the force error and the losses on
# [2.5, 5) s, from plant/contact_force and plant/in_contact).
name: puma560_hybrid_press_circle_ke1e6
description: PUMA 560, the 20 N press and 0.1 m circle on a stiff table (K_e = 1e6 N/m) with the gains tuned for 1e5 (the tool chatters)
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
  plane: {point: [0.6, -0.15, 0.60], normal: [0, 0, 1], K_e: 1e6, B_e: 100, mu: 0.2, slip_velocity: 0.001}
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
  # Joints 2 and 5 past the PUMA 560's peak torques (186.4, 20.1 N*m); the others: no claim (0).
  max_abs_u: {above: [0, 186.4, 0, 0, 20.1, 0]}
  # The chatter: rms_u of joints 3 and 5 above 1.5 times the 1e5 run's (8.2, 1.39 N*m).
  rms_u: {above: [0, 0, 12.3, 0, 2.08, 0]}
  # The chatter in the contact metrics: racsim 89.3 N RMS, 117 contact losses.
  force_error_rms: {above: 50}
  contact_losses: {above: 100}
