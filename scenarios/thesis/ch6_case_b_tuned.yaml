# Thesis chapter 6, case B (Kc = 10 I) with gains found by racsim's searches (the thesis's gains
#   diverge: ch6_case_b.yaml). The delays are kept: triple timing 1 / 2 / 10 ms, one sample each.
#   Searched (docs/thesis.md, chapter 6): K_cv, K_cp, P6, K1, lambda, P1, K3 over about 4700 runs of
#   both stiffness cases. One gain set tracks both cases:
#   compensator K_cv = 220, K_cp = 9000 (the thesis's case B value), P6 = 300 (the thesis's),
#   K_nt from the true stiffness (K_nc = Kc, so P_u = I); link side: the ch. 4-6 robust scheme with
#   K1 = diag(300, 120), lambda = 18, rho = 0, one adaptive feedback block K3 = 50 I, P_f = 20 I,
#   P4 = 0.5 I, the 11-parameter W with x_bar(0) = (1/2, 1/4, ...) of the true values, P1 = 2 I,
#   P2 = 0.005 I; prestart (the controller was holding the arm at rest before t = 0).
# Claim (thesis 6.6): maximum tracking error about 1 degree within |ua| <= 6500.
# racsim finds: holds with these gains: max |e| = (1.00, 0.62) deg; the input is clipped 0.47 % of the
#   time (the first 0.12 s, while the estimates are at 1/4-1/2 of the true values, and a few ms
#   after each payload change). The compensator loop (link held) has a 10.6 deg phase margin at
#   309 rad/s (racsim check). Without prestart it diverges at 0.36 s: with the controller starting
#   at t = 0, uc = -K_cp v acts on the gravity-loaded springs 1 ms after start, the feedforward 10 ms.
# Command: racsim run scenarios/thesis/ch6_case_b_tuned.yaml -o ch6_case_b_tuned.h5
name: ch6_case_b_tuned
description: "ch. 6 flexible-joint arm, case B (Kc = 10 I), searched gains"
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
expect:
  status: completed
  max_abs_e: {below: 0.0209}    # 1.2 degrees
  saturated: {below: 0.01}      # the limit is active less than 1 % of the time
