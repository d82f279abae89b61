# Thesis chapter 6, Figures 6.6-6.7: the flexible-joint arm, case A (Kc = 100 I), the thesis's gains:
#   K1 = diag(720, 840), K3 = 150 I, P1 = 500 I, P2 = 0.005 I, rho = 15, 11-parameter W, flexibility
#   compensator Kcv: 500, Kcp: 15000, P6: 300, Knt: [12e3, 6e3]; |ua| <= 700; triple timing 1 / 2 / 10 ms, one-sample delays.
# Claim (thesis 6.6): maximum tracking error about 1 degree within the saturation limits.
# racsim finds (pinned semantics, SPEC 8): DIVERGES at t = 0.1 s. racsim check: the compensator loop
#   H2 (K_cv s + K_cp) G with its 1 ms delay is unstable (link held: crossover 508 rad/s, phase
#   margin -16.5 deg, radius 1.056), and so is the whole loop with the link side (radius 1.72 per
#   10 ms); with exact frozen estimates and no saturation it still diverges (0.23 s).
#   Gains found by racsim's searches that track this case to 1.0 deg: ch6_case_a_tuned.yaml.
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
integrator: {step: 0.001}   # method auto: rk45_adaptive for this plant
expect:
  status: diverged
  diverged_time: {below: 0.5}
