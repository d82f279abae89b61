# Thesis chapter 5, Figures 5.3-5.4 (solid lines): the decentralized present scheme
# K1 = diag(400, 150), K3 = 400 I, P_f = 20 I, P4 = 0.5 I, no W; 2 ms, m2 doubled on [2, 4) s.
# Claim (thesis 5.5): much smaller errors than PD (ch5_pd).
# racsim finds: holds — max |e| (14.1, 11.7) mrad against PD's (34.8, 38.9).
# Command: racsim run scenarios/thesis/ch5_present.yaml -o ch5_present.h5
name: ch5_present
description: "ch. 5 decentralized present scheme, m2 doubled on [2, 4) s"
duration: 10
plant: {m1: 15.91, m2: 11.36, l1: 0.432, l2: 0.432, damping: [10.8, 3.2], g0: 9.81}
trajectory:
  - cos: [{b: 1, omega: 2}]     # r1 = cos 2t
  - cos: [{b: -1, omega: 5}]    # r2 = -cos 5t
events:
  - {t: 2, param: m2, scale: 2}   # m2 doubled on [2, 4) s
  - {t: 4, param: m2, scale: 0.5}
controller:
  scheme: decentralized
  lambda: 20
  tasks:
    feedback: {period: 0.002, delay_samples: 1}
  feedback: {K1: [400, 150]}
  adaptive_feedback:
    - {Pf: 20, K3: 400, P4: 0.5}
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: 0.02}
  max_integrator_error: {below: 1e-8}
