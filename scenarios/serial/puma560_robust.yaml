# The 6-DOF PUMA 560 of puma560_slotine_li.yaml (SPEC 9; drives on; the same
# trajectory and 2 kg payload on [2, 5) s) under the thesis's chapter 4 present
# scheme: W x_bar with sigma-modification (P2 = 0.005) and the model feedback
# rho M y (rho = 15), K1 y, and the adaptive feedback block K3 Y_f h; the
# joint-wise regressor (4.6.5) generalized per joint (161 parameters, each
# joint its own copy of the base parameters acting on it); x_bar(0) = 1/2, 1/4,
# ... of the true values; dual timing, feedback 1 ms, feedforward 5 ms.
# The thesis's question 7.2, which of these compensators can be removed, is
# answered on this scenario in docs/six_dof.md (scripts/six_dof_ablation.py).
# racsim finds: completed, max |e| = (2.4, 2.1, 2.3, 1.7, 1.6, 4.3) mrad, max |u| =
# (47, 59, 26, 6.7, 4.6, 7.1) N*m. At P = 500 the 5 ms feedforward diverges
# (at 1 ms it is bounded: max |e| <= 1.1 mrad).
# Command: racsim run scenarios/serial/puma560_robust.yaml
name: puma560_robust
description: PUMA 560, 6 DOF, the ch. 4 robust scheme (sigma-mod), joint-wise regressor, dual timing, 2 kg payload on [2, 5) s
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
  scheme: robust
  lambda: 20
  tasks:
    feedback: {period: 0.001, delay_samples: 1}
    feedforward: {period: 0.005, delay_samples: 1}
  feedforward:
    regressor: jointwise
    rho: 15
    x0: {fraction_of_true: [0.5, 0.25]}
  adaptation: {P: 50, P2: 0.005, normalize: true}
  feedback:
    K1: [240, 400, 90, 12, 10, 12]
  adaptive_feedback:
    - {Pf: 20, K3: [400, 600, 150, 30, 30, 30], P4: 0.5}
# Fixed steps: the drives' Coulomb friction is discontinuous at q' = 0 (SPEC 9). A step that
# straddles a reversal has a local error estimate of 4e-4 rad/s (run warns). rk45_adaptive
# chatters while a joint sticks (3.6 M sub-steps, 116 s) and gives max |e| within 0.2 mrad
# of this run's (joint 5: 1.45 against 1.62 mrad), max |u| on joint 1 60 against 47 N*m.
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: 0.006}
  max_abs_u: {below: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # the PUMA 560's peak joint torques
