# Thesis chapter 3, Figure 3.10, at a gain found by search: Slotine-Li, dual timing,
# x_bar(0) = true, P = 5 I instead of the thesis's 40 I.
# Why: under the pinned semantics the 10 ms adaptation is unstable above P ~ 7
# (bisection: 7.77-7.79), so the thesis's P = 40 diverges (ch3_slotine_dual_true).
# racsim finds: completed, max |e| = (11.1, 15.7) mrad.
# The expect: section gates this in CI.
# Command: racsim run scenarios/thesis/ch3_slotine_dual_true_P5.yaml -o ch3_slotine_dual_true_P5.h5
name: ch3_slotine_dual_true_P5
description: "ch. 3 Slotine-Li, dual timing, x_bar(0) = true, searched gain P = 5"
duration: 10
plant: {m1: 15.91, m2: 11.36, l1: 0.432, l2: 0.432, damping: [10.8, 3.2], g0: 9.81}
trajectory:
  - cos: [{b: 1, omega: 5}]     # r1 = cos 5t
  - cos: [{b: 1, omega: 3}]     # r2 = cos 3t
events:
  - {t: 2, param: m2, scale: 2} # the mass of link 2 doubles after 2 s
controller:
  scheme: slotine_li
  lambda: 20
  tasks:
    feedback:    {period: 0.002, delay_samples: 1}
    feedforward: {period: 0.010, delay_samples: 1}
  feedforward: {regressor: coupled7, rho: 0, x0: true}
  adaptation: {P: 5}
  feedback: {K1: [360, 105]}
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: [0.017, 0.024]}
  max_integrator_error: {below: 1e-8}
