# The PUMA 560 of Armstrong, Khatib & Burdick 1986 ("The Explicit Dynamic Model
# and Inertial Parameters of the Puma 560 Arm"), in Craig's modified DH as in the
# Robotics Toolbox's puma560akb model: the second published parameter set, beside
# the consensus set of puma560_slotine_li.yaml (SPEC 9). The paper gives rotor
# inertias and gears, not friction. The same task in its joint conventions (joints 2
# and 3 negated: AKB's ready pose is (0, -pi/2, pi/2, 0, 0, 0), the consensus
# model's (0, pi/2, -pi/2, 0, 0, 0)), the same payload and controller.
# KDL gives the same dynamics for this modified-DH table (tests/model/serial_kdl_test.cpp).
# racsim finds: completed, max |e| = (0.49, 2.2, 1.3, 1.2, 1.6, 3.7) mrad, max |u| = (11, 52,
# 14, 3.6, 2.9, 6.3) N*m; 40 base parameters of 66 (no friction columns).
# Command: racsim run scenarios/serial/puma560_akb_slotine_li.yaml
name: puma560_akb_slotine_li
description: PUMA 560 of Armstrong, Khatib & Burdick 1986 (modified DH), Slotine-Li, base regressor, 2 kg payload on [2, 5) s
duration: 10
plant:
  type: serial
  convention: modified
  g0: 9.81
  # Craig's rows [d_i, a_{i-1}, alpha_{i-1}] (m, m, rad)
  dh:
    - [0,       0,       0]
    - [0.2435,  0,       -1.5707963267948966]
    - [-0.0934, 0.4318,  0]
    - [0.4331,  -0.0203, 1.5707963267948966]
    - [0,       0,       -1.5707963267948966]
    - [0,       0,       1.5707963267948966]
  # mass (kg), centre of mass in the link's frame (m), inertia about it (xx, yy, zz, xy, yz, xz; kg m^2)
  links:
    - {m: 0,    r: [0, 0, 0],          I: [0, 0, 0.35, 0, 0, 0]}
    - {m: 17.4, r: [0.068, 0.006, -0.016], I: [0.13, 0.524, 0.539, 0, 0, 0]}
    - {m: 4.8,  r: [0, -0.070, 0.014], I: [0.066, 0.0125, 0.066, 0, 0, 0]}
    - {m: 0.82, r: [0, 0, -0.019],     I: [1.8e-3, 1.8e-3, 1.3e-3, 0, 0, 0]}
    - {m: 0.34, r: [0, 0, 0],          I: [0.3e-3, 0.3e-3, 0.4e-3, 0, 0, 0]}
    - {m: 0.09, r: [0, 0, 0.032],      I: [0.15e-3, 0.15e-3, 0.04e-3, 0, 0, 0]}
  drives:   # the paper's rotor inertias and gears; its friction is not given
    Jm: [291e-6, 409e-6, 299e-6, 35e-6, 35e-6, 35e-6]
    G: [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686]
trajectory:
  - cos: [{a: -0.8, b: 0.8, omega: 1.5}]
  - cos: [{a: -1.0853981633974483, b: 0.3, omega: 2}]     # joints 2 and 3 turn the other way in AKB's
  - cos: [{a: -2.6415926535897931, b: -0.5, omega: 2.5}]   # frames (its ready pose is (0, -pi/2, pi/2, ...))
  - cos: [{a: -1.0, b: 1.0, omega: 3}]
  - cos: [{a: 0.1853981633974483, b: 0.6, omega: 3.5}]
  - cos: [{a: -1.2, b: 1.2, omega: 4}]
events:
  - {t: 2, param: link6.m, add: 2}
  - {t: 5, param: link6.m, add: -2}
controller:
  scheme: slotine_li
  lambda: 20
  tasks:
    feedback: {period: 0.001, delay_samples: 1}
    feedforward: {period: 0.001, delay_samples: 1}
  feedforward: {regressor: base, x0: zero}
  # P per parameter: 500 over the mean squared norm of its column along the reference (normalize).
  adaptation: {P: 500, normalize: true}
  # About 60 rad/s of velocity-loop bandwidth on each joint's M_ii (drives' armature included).
  feedback:
    K1: [240, 400, 90, 12, 10, 12]
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: 0.006}   # measured 0.49 to 3.7 mrad (the header)
  max_abs_u: {below: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # the PUMA 560's peak joint torques
