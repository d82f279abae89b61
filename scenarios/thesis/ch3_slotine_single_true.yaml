# Thesis chapter 3, Figure 3.8: Slotine–Li's scheme, single timing, x̄(0) = true.
#   Feedback and feedforward both at 2 ms, one-sample delay each.
# Claim (thesis 3.6): tracking errors almost zero between 0 and 2 s with exact initial estimates; the present (2-norm) scheme cuts the
# maximum error of this one by up to 2/3 (that comparison needs the rigid-schemes issue).
# racsim finds (pinned semantics, SPEC 8): completed, max |e| = (5.6, 5.1) mrad (all of it after the mass change at 2 s)
#   The expect: section below gates this in CI (tests/CMakeLists.txt).
# Command: racsim run scenarios/thesis/ch3_slotine_single_true.yaml -o ch3_slotine_single_true.h5
name: ch3_slotine_single_true
description: "ch. 3 Slotine–Li, single timing, x_bar(0) = true, m2 doubled from 2 s"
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
    feedforward: {period: 0.002, delay_samples: 1}
  feedforward: {regressor: coupled7, rho: 0, x0: true}
  adaptation: {P: 20}
  feedback: {K1: [360, 105]}    # alpha_1, alpha_2
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: 0.01}
  max_integrator_error: {below: 1e-8}
