# Thesis chapter 3, Figure 3.9: Slotine–Li's scheme, dual timing, x̄(0) = zero.
#   Feedback at 2 ms, feedforward (W x̄ and its adaptation) at 10 ms, one-sample delay each.
# Claim (thesis 3.6): the present (2-norm) scheme cuts the
# maximum error of this one by up to 2/3 (that comparison needs the rigid-schemes issue).
# racsim finds (pinned semantics, SPEC 8): DIVERGES at t = 0.07 s (|x_bar| > 1e4): the 10 ms adaptation with P = 40
#   is unstable; the critical P under these semantics lies between 5 and 10.
#   The thesis's dual-timing results do not reproduce with this reading (SPEC 8).
#   The expect: section below gates this in CI (tests/CMakeLists.txt).
# Command: racsim run scenarios/thesis/ch3_slotine_dual_zero.yaml -o ch3_slotine_dual_zero.h5
name: ch3_slotine_dual_zero
description: "ch. 3 Slotine–Li, dual timing, x_bar(0) = zero, m2 doubled from 2 s"
duration: 10
plant: {m1: 15.91, m2: 11.36, l1: 0.432, l2: 0.432, damping: [10.8, 3.2], g0: 9.81}
trajectory:
  - cos: [{b: 1, omega: 5}]     # r1 = cos 5t
  - cos: [{b: 1, omega: 3}]     # r2 = cos 3t
events:
  - {t: 2, param: m2, scale: 2} # the mass of link 2 doubles after 2 s
controller:
  scheme: slotine_li
  lambda: 20                    # kappa_1 = kappa_2 = 20
  tasks:
    feedback:    {period: 0.002, delay_samples: 1}
    feedforward: {period: 0.010, delay_samples: 1}
  feedforward: {regressor: coupled7, rho: 0, x0: zero}
  adaptation: {P: 40}
  feedback: {K1: [360, 105]}    # alpha_1, alpha_2
integrator: {method: rk45, step: 0.0005}
expect:
  status: diverged
  diverged_time: {below: 0.5}
