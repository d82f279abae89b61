# Thesis chapter 4, previous scheme at a searched gain: P1 = 50 I, P2 = 0, noise 5e-4, 200 s.
# Claim (thesis 4.6): the integrator law drifts and then goes unstable.
# racsim finds: holds — the estimates drift and the run diverges at t = 78 s.
# Over 100 seeds (docs/thesis.md): every member diverges, at 47.5-101 s (median 83 s); CI runs 25.
# Command: racsim run scenarios/thesis/ch4_previous_P50.yaml -o ch4_previous_P50.h5
#   over seeds (what CI checks): racsim run scenarios/thesis/ch4_previous_P50.yaml --seeds 25
name: ch4_previous_P50
description: "ch. 4 previous scheme (integrator law) at the searched gain P1 = 50, noise, 200 s"
duration: 200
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
  adaptation: {P: 50, P2: 0}
  feedback: {K1: [400, 150]}
  adaptive_feedback:
    - {Pf: 20, K3: 400, P4: 0.5}
logging: {period: 0.01}
integrator: {method: rk45, step: 0.0005}
expect:                       # every member of the ensemble, and the ensemble:
  status: diverged
  diverged_time: {above: 20, below: 200}
  ensemble:
    seeds: 25                  # 200-s runs: 25 in CI, 100 in docs/thesis.md
    p_diverged: {above: 0.85}  # 25 of 25: Wilson [0.867, 1]; 100 of 100: [0.963, 1]
