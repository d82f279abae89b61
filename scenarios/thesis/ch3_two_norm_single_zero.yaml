# Thesis chapter 3, Figure 3.7 (solid lines): the present (2-norm) scheme, single timing,
# x_bar(0) = zero; F_check read literally (DC gain a_check = 20, the default).
# Claim (thesis 3.6): cuts the maximum error of Slotine-Li's scheme by up to 2/3.
# racsim finds (pinned semantics, SPEC 8): DIVERGES at t = 0.02 s (|x_bar| > 1e4). With the literal F_check = 20*20/(s+20)
#   (DC gain 20) the block's gain a_check^2 a_hat = 1.3e9 is ~4000 times chapter 4's
#   K3^2/P4 = 3.2e5. The variant ch3_two_norm_single_zero_unitgain (a_check = 1) reproduces the claim.
# The expect: section gates this in CI; tests/thesis checks the comparison.
# Command: racsim run scenarios/thesis/ch3_two_norm_single_zero.yaml -o ch3_two_norm_single_zero.h5
name: ch3_two_norm_single_zero
description: "ch. 3 present (2-norm) scheme, single timing, x_bar(0) = zero, F_check literal"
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
    feedforward: {period: 0.002, delay_samples: 1}
  feedforward: {regressor: coupled7, rho: 80, x0: zero}
  adaptation: {P: 20}
  feedback: {K1: [360, 105]}    # alpha_1, alpha_2
  adaptive_feedback:
    - {a_check: 20, b_check: 20, a_hat: 3333333.3333333335, b_hat: 3}
integrator: {method: rk45, step: 0.0005}
expect:
  status: diverged
  diverged_time: {below: 0.5}
