# The thesis's two-link arm (links 2 and 3 of a PUMA 560, SPEC 1.1) written as a
# serial plant: a DH table of two links of 0.432 m, point masses m1 = 15.91 kg and
# m2 = 11.36 kg at the link ends, viscous drives (G = 1: the x4, x5 damping), and
# a base turned by 90 degrees about x so that the joints' axes are horizontal and
# gravity acts in the arm's plane. Its M, C and g equal the closed form's
# (tests/model/serial_arm_test.cpp); with the same controller the closed-loop run
# equals the closed form's to round-off (tests/sim/serial_simulation_test.cpp).
#
# Thesis chapter 3's case 3-single-zero (scenarios/thesis/ch3_slotine_single_zero.yaml)
# on it, with the regressor computed from the arm: the base set has 8 parameters
# (ZZ1R, MX1R, MY1, ZZ2, MX2, MY2 and the two dampings: a planar two-link arm's),
# where the thesis's hand-written W has 7 (it also takes MY1 = MY2 = 0).
name: two_link_thesis_slotine_li
description: "the thesis's two-link arm as a serial plant, ch. 3 Slotine-Li, base regressor, m2 doubled from 2 s"
duration: 10
plant:
  type: serial
  g0: 9.81
  base: {rpy: [1.5707963267948966, 0, 0]}
  dh:
    - [0, 0.432, 0]
    - [0, 0.432, 0]
  links:
    - {m: 15.91}
    - {m: 11.36}
  drives: {B: [10.8, 3.2]}
trajectory:
  - cos: [{b: 1, omega: 5}]
  - cos: [{b: 1, omega: 3}]
events:
  - {t: 2, param: link2.m, scale: 2}
controller:
  scheme: slotine_li
  lambda: 20
  tasks:
    feedback:    {period: 0.002, delay_samples: 1}
    feedforward: {period: 0.002, delay_samples: 1}
  feedforward: {regressor: base, x0: zero}
  adaptation: {P: 20}
  feedback: {K1: [360, 105]}
integrator: {method: rk45, step: 0.0005}
