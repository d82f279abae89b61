# The 6-DOF PUMA 560 (the plant, payload and controller of puma560_slotine_li.yaml: Slotine-Li
# with the base regressor from x_bar(0) = 0, 1 ms single timing, 2 kg on link 6 from 2 s to 5 s)
# with its reference in task space (issue 23, item 2; docs/task_space.md): the tool frame 10 cm
# beyond the flange moves on a quintic line (10 cm down and in, the tool turning by 0.27 rad), a
# circle of 5 cm radius in the plane x = 0.6 m (a wall the tool points at, orientation held), and a
# quintic line back. All six components; the inverse kinematics (damped least squares, exact
# q', q'') gives r, r', r''; the path is checked at every 0.5 ms step when the scenario is read:
# sigma_min of J stays above 0.05 (the shipped joint path of puma560_slotine_li passes within
# 2.3e-5 rad of the wrist singularity; this one keeps q5 near pi/4, away from all three).
#
# The bound: while a joint is slow or held, its drive's Coulomb friction sticks it against the
# feedback, y = e' + lambda e with K1 y = |G| Tc: e_i = |G_i| max|Tc_i| / (K1_i lambda) = (5.7, 1.7,
# 3.9, 5.4, 5.2, 3.4) mrad (joint 2 also carries the gravity the estimate is still learning).
# racsim finds: completed, max|e| = (5.7, 2.8, 5.0, 5.6, 4.9, 2.7) mrad, the tool within 4.0 mm of
# its path (error/tool_p), max|u| = (32, 66, 17, 1.6, 1.6, 1.2) N*m. expect: max|e| below 8 mrad,
# 1.4 times the largest friction error. Command: racsim run scenarios/serial/puma560_task_line_circle.yaml
name: puma560_task_line_circle
description: "PUMA 560 tool on a line and a circle in task space (IK reference), Slotine-Li, 2 kg payload on [2, 5) s; max|e| below 8 mrad (the drives' friction)"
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
  tool: {link: link6, xyz: [0, 0, 0.1]}
task_trajectory:
  # all six components (the default for six joints)
  ik: {sigma_min: 0.05, q_seed: [0, 0.7853981633974483, 3.141592653589793, 0, 0.7853981633974483, 0]}
  segments:
    - {type: hold, t0: 0, t1: 0.5, pose: {xyz: [0.70, -0.15, 0.65], rpy: [0, 1.5707963267948966, 0]}}
    - {type: quintic, t0: 0.5, t1: 2, to: {xyz: [0.60, -0.15, 0.55], rpy: [0, 1.3, 0.2]}}
    # normal x: u = base y, w = base z; the start (angle 0) is the centre + 5 cm along y
    - {type: circle, t0: 2, t1: 6, centre: [0.60, -0.20, 0.55], radius: 0.05, normal: [1, 0, 0],
       angle: 6.283185307179586, scaling: quintic}
    - {type: line, t0: 6.5, t1: 8, scaling: quintic, to: {xyz: [0.70, -0.15, 0.65], rpy: [0, 1.5707963267948966, 0]}}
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
  # One gain for every parameter (the normalization of puma560_slotine_li divides by the columns'
  # excitation along the reference, which this slow path barely gives some of: their gains explode).
  adaptation: {P: 5}
  # About 60 rad/s of velocity-loop bandwidth on each joint's M_ii (drives' armature included).
  feedback:
    K1: [240, 400, 90, 12, 10, 12]
# Fixed steps: the drives' Coulomb friction is discontinuous at q' = 0 (SPEC 9). A step that
# straddles a reversal has a local error estimate of 4e-4 rad/s (run warns); rk45_adaptive
# agrees to 1e-5 rad on max |e| but chatters while a joint sticks (1.5 M sub-steps, 21 s).
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: 0.008}   # the friction errors |G| Tc / (K1 lambda), at most 5.7 mrad, times 1.4
  max_abs_u: {below: [97.6, 186.4, 89.4, 24.2, 20.1, 21.3]}  # the PUMA 560's peak joint torques
