# Thesis chapter 6, Figures 6.8-6.9: the flexible-joint arm, case B (Kc = 10 I), the thesis's gains:
#   K1 = diag(720, 840), K3 = 150 I, P1 = 500 I, P2 = 0.005 I, rho = 15, 11-parameter W, flexibility
#   compensator Kcv: 300, Kcp: 9000, P6: 300, Knt: [8e4, 4e4]; |ua| <= 6500; triple timing 1 / 2 / 10 ms, one-sample delays.
# Claim (thesis 6.6): maximum tracking error about 1 degree within the saturation limits.
# racsim finds (pinned semantics, SPEC 8): DIVERGES at t = 0.1 s. racsim check calls both loops
#   stable (link held: margin 2.1 deg, radius 0.994; whole loop: worst radius 0.990 per 10 ms), so
#   the causes are elsewhere: P1 = 500 makes the estimates run away (0.06 s, also without
#   saturation), and with exact frozen estimates these gains need |ua| up to 8e4, 12 times the
#   6500 limit (completes without the limit, diverges at 0.34 s with it).
#   Gains found by racsim's searches that track this case to 1.0 deg: ch6_case_b_tuned.yaml.
# Command: racsim run scenarios/thesis/ch6_case_b.yaml -o ch6_case_b.h5
name: ch6_case_b
description: "ch. 6 flexible-joint arm, case B (Kc = 10 I), thesis gains"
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
  flexibility: {Kcv: 300, Kcp: 9000, P6: 300, Knt: [8e4, 4e4]}
integrator: {step: 0.001}   # method auto: rk45_adaptive for this plant
expect:
  status: diverged
  diverged_time: {below: 0.5}
