# The thesis's flexible-joint two-link arm (chapter 6, case A: Kc = 100 I) written
# as a flexible_serial plant: the link side is two_link_thesis_slotine_li.yaml's
# serial arm (link damping as drives with G = 1), each joint Spong's spring and
# actuator with the thesis's N, Ja, Ba, Fc, kf. The searched gains of
# scenarios/thesis/ch6_case_a_tuned.yaml, with the serial arm's joint-wise
# regressor (computed from the arm, with the reflected actuator terms Je, Be).
# With the same feedforward (true estimates held) the run equals the closed
# form's to round-off (tests/sim/serial_simulation_test.cpp); `racsim check`
# prints the design report for it, both loops, as for flexible2.
name: two_link_flexible
description: "the thesis's flexible-joint arm as a flexible_serial plant, case A, searched gains"
duration: 10
plant:
  type: flexible_serial
  g0: 9.81
  base: {rpy: [1.5707963267948966, 0, 0]}
  dh: [[0, 0.432, 0], [0, 0.432, 0]]
  links: [{m: 15.91}, {m: 11.36}]
  drives: {B: [10.8, 3.2]}
  N: 100
  Ja: 0.005
  Ba: 0.02
  Kc: 100
  Fc: 50
  kf: 50
trajectory:
  - cos: [{b: -1, omega: 3}]
  - cos: [{b: -1, omega: 2.5}]
events:
  - {t: 2, param: link2.m, add: 5}
  - {t: 5, param: link2.m, add: -5}
saturation: 700
controller:
  scheme: flexible
  prestart: true
  lambda: 18
  feedforward: {rho: 0}
  adaptation: {P: 2, P2: 0.005}
  feedback: {K1: [300, 120]}
  adaptive_feedback: [{K3: 50, Pf: 20, P4: 0.5}]
  flexibility: {Kcv: 220, Kcp: 9000, P6: 300, Knc: 100}
integrator: {step: 0.001}
