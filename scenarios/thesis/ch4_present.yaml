# Thesis chapter 4, Figures 4.7-4.9: the present scheme (sigma-modification P1 = 800 I, P2 = 0.005 I)
# with sensor noise 5e-4, dual timing 2/10 ms, 10-parameter joint-wise W.
# Claim (thesis 4.6): bounded; modification of the adaptation law prevents the drift.
# racsim finds (pinned semantics, SPEC 8): DIVERGES at t = 0.07 s: P1 = 800 is far beyond the
#   stable range of the 10 ms adaptation (unstable above P1 ~ 50-100 here, even at 2 ms at 800).
#   ch4_present_P50 (P1 = 50, P2 = 0.02, found by search) shows the claim.
# Over 100 seeds (docs/thesis.md): every member diverges, at 0.07 s.
# Command: racsim run scenarios/thesis/ch4_present.yaml -o ch4_present.h5
#   over seeds (what CI checks): racsim run scenarios/thesis/ch4_present.yaml --seeds 100
name: ch4_present
description: "ch. 4 present scheme (sigma-mod), thesis gains P1 = 800, P2 = 0.005, noise"
duration: 30
plant: {m1: 15.91, m2: 11.36, l1: 0.432, l2: 0.432, damping: [10.8, 3.2], g0: 9.81}
trajectory:
  - cos: [{b: -1, omega: 1}]    # r1 = -cos t
  - cos: [{b: -1, omega: 2}]    # r2 = -cos 2t
events:
  - {t: 2, param: m2, scale: 2}   # m2 doubled on [2, 4) s
  - {t: 4, param: m2, scale: 0.5}
noise: {type: uniform, q: 5e-4, qd: 5e-4, seed: 1}   # thesis: uniform, max 5e-4 (drand48)
controller:
  scheme: robust
  lambda: 20
  tasks:
    feedback:    {period: 0.002, delay_samples: 1}
    feedforward: {period: 0.010, delay_samples: 1}
  feedforward:
    regressor: jointwise10
    rho: 15
    x0: {fraction_of_true: [0.5, 0.25, 0.5, 0.25, 0.5, 0.25, 0.5, 0.25, 0.5, 0.25]}  # 1/4 - 1/2 of true
  adaptation: {P: 800, P2: 0.005}
  feedback: {K1: [400, 150]}
  adaptive_feedback:
    - {Pf: 20, K3: 400, P4: 0.5}
logging: {period: 0.01}
integrator: {method: rk45, step: 0.0005}
expect:                       # every member of the ensemble, and the ensemble:
  status: diverged
  diverged_time: {below: 1}
  ensemble:
    seeds: 100
    p_diverged: {above: 0.95}  # 100 of 100: Wilson [0.963, 1]
