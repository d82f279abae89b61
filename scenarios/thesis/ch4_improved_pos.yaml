# Thesis chapter 4, the improved adaptation law (4.4.20), never simulated in the thesis:
# P1 = 50 I with the leak switched on bounds x* = 1.5 x the nominal true values, p5 = 1, noise 5e-4, 200 s.
# SPEC claim: no drift with noise (like sigma-mod) and no residual leak while the estimates
#   stay inside the bounds. Compare ch4_present_P50 (sigma-mod) and ch4_previous_P50 (integrator).
# racsim finds: bounded over 200 s with noise (bounds 3 x nominal, p5 = 0.05, drift and diverge
#   near t = 100 s: inside the dead zone the law is the integrator law). Without noise the residual
#   RMS error after 40 s is ~25 % below sigma-mod's, not zero (the sampling delay leaves one).
#   Numbers in docs/thesis.md.
# Over 100 seeds (docs/thesis.md): no member diverges (P(diverged) < 0.037 at 95 %); every member
#   meets the bounds below. CI runs 25 seeds.
# Command: racsim run scenarios/thesis/ch4_improved_pos.yaml -o ch4_improved_pos.h5
#   over seeds (what CI checks): racsim run scenarios/thesis/ch4_improved_pos.yaml --seeds 25
name: ch4_improved_pos
description: "ch. 4 improved law (4.4.20), P1 = 50, x* = 1.5 nominal, noise, 200 s"
duration: 200
plant: {m1: 15.91, m2: 11.36, l1: 0.432, l2: 0.432, damping: [10.8, 3.2], g0: 9.81}
trajectory:
  - cos: [{b: -1, omega: 1}]    # r1 = -cos t
  - cos: [{b: -1, omega: 2}]    # r2 = -cos 2t
events:
  - {t: 2, param: m2, scale: 2}   # m2 doubled on [2, 4) s
  - {t: 4, param: m2, scale: 0.5}
noise: {type: uniform, q: 5e-4, qd: 5e-4, seed: 1}   # thesis: uniform, max 5e-4 (drand48)
controller:
  scheme: robust
  lambda: 20
  tasks:
    feedback:    {period: 0.002, delay_samples: 1}
    feedforward: {period: 0.010, delay_samples: 1}
  feedforward:
    regressor: jointwise10
    rho: 15
    x0: {fraction_of_true: [0.5, 0.25, 0.5, 0.25, 0.5, 0.25, 0.5, 0.25, 0.5, 0.25]}  # 1/4 - 1/2 of true
  adaptation: {P: 50, law: deadzone_pos, x_star: [3.18, 3.18, 7.635, 16.2, 7.221, 8.667, 3.18, 3.18, 4.8, 7.221], p5: 1}
  feedback: {K1: [400, 150]}
  adaptive_feedback:
    - {Pf: 20, K3: 400, P4: 0.5}
logging: {period: 0.01}
integrator: {method: rk45, step: 0.0005}
expect:                       # every member of the ensemble, and the ensemble:
  status: completed
  peak_xbar_norm: {below: 40}
  max_abs_e: {below: 0.006}
  ensemble:
    seeds: 25                  # 200-s runs: 25 in CI, 100 in docs/thesis.md
    p_diverged: {below: 0.15}  # 0 of 25: Wilson [0, 0.133]; 0 of 100: [0, 0.037]
