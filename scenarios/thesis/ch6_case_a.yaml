# Thesis chapter 6, Figures 6.6-6.7: the flexible-joint arm, case A (Kc = 100 I), the thesis's gains:
#   K1 = diag(720, 840), K3 = 150 I, P1 = 500 I, P2 = 0.005 I, rho = 15, 11-parameter W, flexibility
#   compensator Kcv: 500, Kcp: 15000, P6: 300, Knt: [12e3, 6e3]; |ua| <= 700; triple timing 1 / 2 / 10 ms, one-sample delays.
# Claim (thesis 6.6): maximum tracking error about 1 degree within the saturation limits.
# racsim finds (pinned semantics, SPEC 8): DIVERGES at t = 0.1 s. K1 = 840 alone is beyond the 2 ms
#   loop's limit (the rigid arm with these link-side gains diverges within 0.06 s even at P1 = 1;
#   the PD limit with equal gains at 2 ms is 588, docs/bounds.md), and the compensator loop
#   H2 (K_cv s + K_cp) G with the 1 ms delay has no phase margin left at its ~550 rad/s crossover.
#   No gain set tried so far tracks (issue 5 continues: the design report's discrete-loop
#   analysis and a search over K_cv, K_cp, P6, K1, P1 are next).
# Command: racsim run scenarios/thesis/ch6_case_a.yaml -o ch6_case_a.h5
name: ch6_case_a
description: "ch. 6 flexible-joint arm, case A (Kc = 100 I), thesis gains"
duration: 10
plant: {type: flexible2, m1: 15.91, m2: 11.36, l1: 0.432, l2: 0.432, damping: [10.8, 3.2], g0: 9.81,
        N: 100, Ja: 0.005, Ba: 0.02, Kc: 100, Fc: 50, kf: 50}
trajectory:
  - cos: [{b: -1, omega: 3}]      # r1 = -cos 3t
  - cos: [{b: -1, omega: 2.5}]    # r2 = -cos 2.5t
events:
  - {t: 2, param: m2, add: 5}
  - {t: 5, param: m2, add: -5}
saturation: 700
controller:
  scheme: flexible
  flexibility: {Kcv: 500, Kcp: 15000, P6: 300, Knt: [12e3, 6e3]}
integrator: {method: rk45_adaptive, step: 0.001, rtol: 1e-7, atol: 1e-9}
expect:
  status: diverged
  diverged_time: {below: 0.5}
