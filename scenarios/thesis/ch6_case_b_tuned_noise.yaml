# Thesis chapter 6, case B, the searched gains of ch6_case_b_tuned.yaml with the thesis's sensor noise
#   (uniform 5e-4 on every measured angle and rate, as chapters 4 and 5): section 6.5's noise filter P6.
# racsim finds over 100 seeds: no member diverges; every member tracks within 1.2 deg (max |e| up to
#   (1.01, 0.63) deg); the input is clipped more often than without noise (the 1 % of the
#   noise-free scenario: median 1.67 %, every member above 1.29 %). At noise 2e-3, 100 of 100 members diverge.
# Command: racsim run scenarios/thesis/ch6_case_b_tuned_noise.yaml --seeds 100
name: ch6_case_b_tuned_noise
description: "ch. 6 flexible-joint arm, case B (Kc = 10 I), searched gains, sensor noise 5e-4"
duration: 10
plant: {type: flexible2, m1: 15.91, m2: 11.36, l1: 0.432, l2: 0.432, damping: [10.8, 3.2], g0: 9.81,
        N: 100, Ja: 0.005, Ba: 0.02, Kc: 10, Fc: 50, kf: 50}
trajectory:
  - cos: [{b: -1, omega: 3}]      # r1 = -cos 3t
  - cos: [{b: -1, omega: 2.5}]    # r2 = -cos 2.5t
events:
  - {t: 2, param: m2, add: 5}
  - {t: 5, param: m2, add: -5}
saturation: 6500
noise: {type: uniform, q: 5e-4, qd: 5e-4, seed: 1}   # thesis: uniform, max 5e-4 (drand48)
controller:
  scheme: flexible
  prestart: true
  lambda: 18
  feedforward: {rho: 0}
  adaptation: {P: 2, P2: 0.005}
  feedback: {K1: [300, 120]}
  adaptive_feedback: [{K3: 50, Pf: 20, P4: 0.5}]
  flexibility: {Kcv: 220, Kcp: 9000, P6: 300, Knc: 10}
integrator: {step: 0.001}   # method auto: rk45_adaptive (rtol 1e-8, atol 1e-10) for this plant
expect:                         # every member of the ensemble, and the ensemble:
  status: completed
  max_abs_e: {below: 0.0209}    # 1.2 degrees, as without noise
  ensemble:
    seeds: 100
    p_diverged: {below: 0.05}   # 0 of 100: Wilson [0, 0.037]
    saturated: {q05: {above: 0.01}}  # clipped 1.41 % (q05), 1.67 % (median), 2.27 % (max)
