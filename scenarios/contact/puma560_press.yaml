# The PUMA 560 (SPEC 9, drives on) under the chapter 3 Slotine-Li scheme in joint space, with a
# tool 10 cm along link 6's z, pressed on a table (issue 23, item 3; docs/contact.md). The joint
# reference starts at qn = (0, pi/4, pi, 0, pi/4, 0), where the tool's origin is 37 mm above the
# table's surface z = 0.621 m; a quintic on joint 2 (pi/4 -> pi/4 - 0.06 on [0.5, 1.5] s) brings
# the reference point 5.1 mm under the surface, a filtered step of +0.06 rad at 6 s lifts it off.
# Table: K_e = 1e5 N/m, B_e = 100 N*s/m, mu = 0.2. The joint-space law does not know the table.
#
# Claim (expect): the press is held by the arm's joint-space stiffness K1 lambda in series with
# the table's, and the weakest joint yields: the wrist's joint 5 (K1 lambda = 10 * 20 = 200
# N*m/rad) carries about F l = 50 N * 0.09 m = 4.5 N*m, so e5 = F l / (K1 lambda) ~ 22 mrad, the
# other joints a few mrad; the torques stay within the PUMA's peaks. racsim finds: completed,
# touch at 1.175 s, lift-off at 6.03 s (one contact loss), F_n 51-54 N, 0.58 mm into the table,
# max |e| = (0.34, 5.8, 6.2, 3.6, 23, 0.74) mrad, max |u| = (11, 63, 14, 2.7, 6.2, 0.28) N*m.
# The adaptation gain: P = 500 (puma560_slotine_li.yaml's) diverges at the touch (1.31 s,
# |x_bar| > 1e4): the contact's torque is a model error to the adaptive law, which the estimates
# chase; P = 1 here.
# Command: racsim run scenarios/contact/puma560_press.yaml
name: puma560_press
description: PUMA 560, Slotine-Li in joint space, the tool pressed 5 mm into a table at K_e = 1e5 N/m
duration: 10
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
trajectory:
  - cos: [{a: 0, b: 0, omega: 0}]
  - quintic: {q0: 0.7853981633974483, q1: 0.7253981633974483, t0: 0.5, t1: 1.5}
    steps: [{amplitude: 0.06, t0: 6}]
  - cos: [{a: 3.141592653589793, b: 0, omega: 0}]
  - cos: [{a: 0, b: 0, omega: 0}]
  - cos: [{a: 0.7853981633974483, b: 0, omega: 0}]
  - cos: [{a: 0, b: 0, omega: 0}]
controller:
  scheme: slotine_li
  lambda: 20
  tasks:
    feedback: {period: 0.001, delay_samples: 1}
    feedforward: {period: 0.001, delay_samples: 1}
  feedforward: {regressor: base, x0: zero}
  # P per parameter: 1 over the mean squared norm of its column along the reference (normalize).
  adaptation: {P: 1, normalize: true}
  # About 60 rad/s of velocity-loop bandwidth on each joint's M_ii (drives' armature included).
  feedback:
    K1: [240, 400, 90, 12, 10, 12]
environment:
  plane: {point: [0.7, -0.15, 0.621], normal: [0, 0, 1], K_e: 1e5, B_e: 100, mu: 0.2, slip_velocity: 0.001}
ft_sensor: {period: 0.001, delay_samples: 1, noise: {type: gaussian, force: 0.2, torque: 0.005}, cutoff: 100, frame: tool}
# Fixed steps with the contact's transitions located inside them (sim/integrator.h).
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: [0.002, 0.012, 0.012, 0.008, 0.03, 0.002]}  # 1.3 to 2x the measured; e5 ~ F l / (K1 lambda)
  max_abs_u: {below: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # the PUMA 560's peak joint torques
