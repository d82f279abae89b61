# Thesis chapter 3, Figure 3.7 (solid lines): the present (2-norm) scheme, single timing,
# x_bar(0) = zero; F_check read with unit DC gain (a_check = 1, chapters 4-6's Y_f).
# Claim (thesis 3.6): cuts the maximum error of Slotine-Li's scheme by up to 2/3.
# racsim finds (pinned semantics, SPEC 8): completed; max |e| cut by 58-65 % against Slotine-Li (ch3_slotine_single_zero): the
#   thesis's "up to 2/3" holds under this reading of F_check (unit DC gain, SPEC 8).
# The expect: section gates this in CI; tests/thesis checks the comparison.
# Command: racsim run scenarios/thesis/ch3_two_norm_single_zero_unitgain.yaml -o ch3_two_norm_single_zero_unitgain.h5
name: ch3_two_norm_single_zero_unitgain
description: "ch. 3 present (2-norm) scheme, single timing, x_bar(0) = zero, F_check unitgain"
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
    - {a_check: 1, b_check: 20, a_hat: 3333333.3333333335, b_hat: 3}
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: [0.0045, 0.0035]}
  max_integrator_error: {below: 1e-8}
