# puma560_slotine_li.yaml with the arm read from a URDF file (puma560.urdf,
# written from the DH table by scripts/dh_to_urdf.py): kinematics and inertias
# from the URDF, the drives (which URDF cannot state) from here. The two give
# the same dynamics (tests/io/urdf_reader_test.cpp); without adaptation the same
# run to 4e-16 rad. The adaptive runs differ a little: the URDF's link frames are
# not the DH frames, so its standard and base parameters are other combinations.
#
# Trajectory: each joint a + b cos(w t) about the nominal pose qn = (0, pi/4,
# pi, 0, pi/4, 0), at rest at t = 0, peak speeds 1.2 to 4.8 rad/s (the PUMA's
# wrist is its fast part). Payload: 2 kg lumped at link 6's centre of mass from
# 2 s to 5 s (the PUMA 560 carries 2.5 kg). Single timing, 1 ms, one-sample delay.
# racsim finds: completed, max |e| = (2.0, 2.2, 1.4, 3.1, 2.2, 1.9) mrad, max |u| =
# (49, 58, 25, 9.9, 6.7, 8.2) N*m (the DH form's run: 2.0, 2.2, 1.3, 2.9, 2.3, 1.9 mrad).
# Command: racsim run scenarios/serial/puma560_urdf_slotine_li.yaml
name: puma560_urdf_slotine_li
description: PUMA 560 from its URDF, 6 DOF, Slotine-Li with the base regressor, 2 kg payload on [2, 5) s
duration: 10
plant:
  type: serial
  urdf: puma560.urdf     # the same arm as puma560_slotine_li.yaml's DH table (scripts/dh_to_urdf.py)
  g0: 9.81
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
# Fixed steps: the drives' Coulomb friction is discontinuous at q' = 0 (SPEC 9). A step that
# straddles a reversal has a local error estimate of 4e-4 rad/s (run warns); rk45_adaptive
# agrees to 1e-5 rad on max |e| but chatters while a joint sticks (1.5 M sub-steps, 21 s).
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: 0.006}   # measured 1.4 to 3.1 mrad (check the header)
  max_abs_u: {below: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # the PUMA 560's peak joint torques
