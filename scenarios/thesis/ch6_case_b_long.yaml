# Thesis chapter 6, Figure 6.10: case B (Kc = 10 I) over a long run, for parameter drift. The gains of
#   ch6_case_b_tuned.yaml (found by racsim's searches; the thesis's gains diverge at 0.1 s), 200 s:
#   the payload changes at 2 s and 5 s, then the periodic trajectory for 195 s.
# Claim (thesis 6.6): no drift of the estimates over a long run.
# racsim finds: holds. The estimates stay bounded (peak |x_bar| 14.3; the true vector's norm is 15.8)
#   and settle: the least-squares slope of |x_bar| over the last 50 s is 9e-4 /s (0.3 % of |x_bar|
#   over those 50 s; 2e-4 /s over the last 75 s of a 300-s run), and max |e| over the last
#   100 s falls to (0.16, 0.23) deg from (1.00, 0.62) deg in the first 10 s. Noise-free, the pure
#   integrator law (P2 = 0) does not drift either (slope 1.1e-3 /s); the estimates do not all
#   converge to the true values (the trajectory does not excite all 11 parameters).
# Command: racsim run scenarios/thesis/ch6_case_b_long.yaml -o ch6_case_b_long.h5
name: ch6_case_b_long
description: "ch. 6 flexible-joint arm, case B (Kc = 10 I), searched gains, 200 s"
duration: 200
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
integrator: {step: 0.001}   # method auto: rk45_adaptive for this plant
logging: {period: 0.01}
expect:
  status: completed
  max_abs_e: {below: 0.0209}    # 1.2 degrees
  peak_xbar_norm: {below: 20}
  drift: {below: 0.002}
