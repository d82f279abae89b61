# Thesis chapter 5, Figures 5.3-5.4 (dashed lines): the PD controller u = K1 y.
#   Feedback at 2 ms with a one-sample delay; m2 doubled on [2, 4) s.
# Claim (thesis 5.5): the decentralized present scheme has much smaller errors
# than this PD (that comparison needs the rigid-schemes issue).
# racsim finds (pinned semantics, SPEC 8): completed, max |e| = (34.8, 38.9) mrad, max |u| = (427, 271) N*m
#   The expect: section below gates this in CI (tests/CMakeLists.txt).
# Command: racsim run scenarios/thesis/ch5_pd.yaml -o ch5_pd.h5
name: ch5_pd
description: "ch. 5 PD, K1 = diag(600, 225), m2 doubled on [2, 4) s"
duration: 10
plant: {m1: 15.91, m2: 11.36, l1: 0.432, l2: 0.432, damping: [10.8, 3.2], g0: 9.81}
trajectory:
  - cos: [{b: 1, omega: 2}]     # r1 = cos 2t
  - cos: [{b: -1, omega: 5}]    # r2 = -cos 5t
events:
  - {t: 2, param: m2, scale: 2}
  - {t: 4, param: m2, scale: 0.5}
controller:
  scheme: pd
  lambda: 20
  tasks:
    feedback: {period: 0.002, delay_samples: 1}
  feedback: {K1: [600, 225]}
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: 0.06}
  max_integrator_error: {below: 1e-8}
