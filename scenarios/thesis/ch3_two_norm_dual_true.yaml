# Thesis chapter 3, Figure 3.10 (solid lines): the present (2-norm) scheme, dual timing,
# x_bar(0) = true; F_check read literally (DC gain a_check = 20, the default).
# Claim (thesis 3.6): cuts the maximum error of Slotine-Li's scheme by up to 2/3.
# racsim finds (pinned semantics, SPEC 8): DIVERGES before 0.1 s, as the dual-timing Slotine-Li case does at P = 40
#   (critical P ~ 7); no reading tried (unit-gain F_check, adaptation at 2 ms,
#   delay 0) gives a bounded dual-timing run with the thesis's gains (docs/thesis.md).
# The expect: section gates this in CI; tests/thesis checks the comparison.
# Command: racsim run scenarios/thesis/ch3_two_norm_dual_true.yaml -o ch3_two_norm_dual_true.h5
name: ch3_two_norm_dual_true
description: "ch. 3 present (2-norm) scheme, dual timing, x_bar(0) = true, F_check literal"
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
  feedforward: {regressor: coupled7, rho: 40, x0: true}
  adaptation: {P: 40}
  feedback: {K1: [360, 105]}    # alpha_1, alpha_2
  adaptive_feedback:
    - {a_check: 20, b_check: 20, a_hat: 833333.3333333334, b_hat: 3}
integrator: {method: rk45, step: 0.0005}
expect:
  status: diverged
  diverged_time: {below: 0.5}
