# The 6-DOF PUMA 560 (scenarios/serial/puma560_slotine_li.yaml's arm) under impedance control in
# free space (docs/force_control.md): the tool is held to the tool frame of a joint reference by a
# spring K and a damper D per direction of the base frame, u = J^T (K e_x + D e_v) + g(q), J at the
# measured q, gravity compensated at the true parameters. No force sensor, no environment: the
# check that the task-space signals (the tool's pose and twist at the measured q, the reference's
# tool frame from r, r', r'') and the J^T map drive the arm where the joint-space laws do.
#
# Reference: each joint a + b cos(w t), at rest at t = 0, the wrist kept at q5 in [pi/4, pi/4 + 0.4]
# rad, away from its singularity at q5 = 0. Single timing, 1 ms, one-sample delay.
# Gains: K = 1e4 N/m, D = 400 N*s/m in translation; 200 N*m/rad, 8 N*m*s/rad in rotation.
# Claim checked (expect): a spring deflects by load/stiffness. Here the load is mostly the drives'
# Coulomb friction (|G| Tc: up to 25 N*m at joint 1, 0.85 N*m at the wrist), against joint-space
# stiffnesses J^T K J of ~2500 N*m/rad at joint 1 (the tool ~0.5 m out) and ~200 N*m/rad at the
# wrist: deflections of ~0.01-0.02 rad, which racsim gives (max |e| = 0.015, 0.013, 0.017, 0.039,
# 0.021, 0.022 rad). Bound: every joint error below 0.05 rad, and the run completes.
# tests/sim/serial_simulation_test.cpp checks the law's other half: doubling K and D halves them.
name: puma560_impedance_free
description: PUMA 560, impedance control of the tool frame in free space, gravity compensated
duration: 5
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
  # The tool: 5 cm out along the flange's z axis.
  tool: {link: link6, xyz: [0, 0, 0.05]}
trajectory:
  - cos: [{a: -0.3, b: 0.3, omega: 1.0}]
  - cos: [{a: 0.9353981633974483, b: -0.15, omega: 1.5}]
  - cos: [{a: 2.9415926535897931, b: 0.2, omega: 1.2}]
  - cos: [{a: -0.3, b: 0.3, omega: 2.0}]
  - cos: [{a: 0.9853981633974483, b: -0.2, omega: 2.0}]
  - cos: [{a: -0.5, b: 0.5, omega: 2.5}]
controller:
  scheme: impedance
  tasks:
    feedback: {period: 0.001, delay_samples: 1}
  impedance:
    K: [10000, 10000, 10000, 200, 200, 200]
    D: [400, 400, 400, 8, 8, 8]
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: 0.05}
