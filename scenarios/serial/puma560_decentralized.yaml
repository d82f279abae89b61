# The 6-DOF PUMA 560 of puma560_slotine_li.yaml under the thesis's chapter 5
# decentralized scheme: per joint K1 y and the adaptive feedback block K3 Y_f h,
# no model of the arm. 1 ms, one-sample delay.
# racsim finds: completed, max |e| = (5.6, 4.6, 5.3, 11, 10, 15) mrad, max |u| =
# (43, 61, 26, 3.8, 2.9, 5.7) N*m: two to eight times the errors of the ch. 4
# scheme with its model (puma560_robust.yaml).
# Command: racsim run scenarios/serial/puma560_decentralized.yaml
name: puma560_decentralized
description: PUMA 560, 6 DOF, the ch. 5 decentralized scheme (no model), 2 kg payload on [2, 5) s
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
trajectory:
  - cos: [{a: -0.8, b: 0.8, omega: 1.5}]
  - cos: [{a: 1.0853981633974483, b: -0.3, omega: 2}]
  - cos: [{a: 2.6415926535897931, b: 0.5, omega: 2.5}]
  - cos: [{a: -1.0, b: 1.0, omega: 3}]
  - cos: [{a: 0.1853981633974483, b: 0.6, omega: 3.5}]
  - cos: [{a: -1.2, b: 1.2, omega: 4}]
events:
  - {t: 2, param: link6.m, add: 2}
  - {t: 5, param: link6.m, add: -2}
controller:
  scheme: decentralized
  lambda: 20
  tasks:
    feedback: {period: 0.001, delay_samples: 1}
  feedback:
    K1: [240, 400, 90, 12, 10, 12]
  adaptive_feedback:
    - {Pf: 20, K3: [400, 600, 150, 30, 30, 30], P4: 0.5}
# Fixed steps: the drives' Coulomb friction is discontinuous at q' = 0 (SPEC 9). A step that
# straddles a reversal has a local error estimate of 4e-4 rad/s (run warns); rk45_adaptive
# agrees to 2e-6 rad on max |e| but chatters while a joint sticks (4.4 M sub-steps, 141 s).
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: 0.03}
  max_abs_u: {below: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}
