# Thesis chapter 3, Figure 3.9 (solid lines): the present (2-norm) scheme, dual timing, x_bar(0) = zero,
# under the readings where the claim holds: rho M_bar y computed with the 2 ms feedback
# (the thesis calls it "a feedback compensator whose gain is M_bar", 3.5 remark 2), unit-gain
# F_check (a_check = 1), and the searched adaptation gain P = 5 (the thesis's P = 40 diverges: the
# 10 ms adaptation is unstable above P ~ 7). rho = 40, a_hat = 2.5e6/3, b_hat = 3 as the thesis.
# Claim (thesis 3.6): cuts the maximum error of Slotine-Li's scheme by up to 2/3.
# racsim finds: holds — max |e| (8.4, 6.0) mrad against Slotine-Li's (13.6, 24.1) at the same P
#   (ch3_slotine_dual_zero_P5). tests/thesis checks the comparison.
# Command: racsim run scenarios/thesis/ch3_two_norm_dual_zero_P5_rhofb.yaml -o ch3_two_norm_dual_zero_P5_rhofb.h5
name: ch3_two_norm_dual_zero_P5_rhofb
description: "ch. 3 present scheme, dual timing, x_bar(0) = zero, rho M y at 2 ms, unit-gain F_check, P = 5"
duration: 10
plant: {m1: 15.91, m2: 11.36, l1: 0.432, l2: 0.432, damping: [10.8, 3.2], g0: 9.81}
trajectory:
  - cos: [{b: 1, omega: 5}]     # r1 = cos 5t
  - cos: [{b: 1, omega: 3}]     # r2 = cos 3t
events:
  - {t: 2, param: m2, scale: 2} # the mass of link 2 doubles after 2 s
controller:
  scheme: two_norm
  lambda: 20
  tasks:
    feedback:    {period: 0.002, delay_samples: 1}
    feedforward: {period: 0.010, delay_samples: 1}
  feedforward: {regressor: coupled7, rho: 40, x0: zero, rho_task: feedback}
  adaptation: {P: 5}
  feedback: {K1: [360, 105]}
  adaptive_feedback:
    - {a_check: 1, b_check: 20, a_hat: 833333.3333333334, b_hat: 3}
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: [0.0126, 0.009]}
  max_integrator_error: {below: 1e-8}
