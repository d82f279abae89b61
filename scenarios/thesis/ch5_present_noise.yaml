# Thesis chapter 5, Figures 5.5-5.6: the decentralized present scheme with sensor noise 5e-4.
# Claim (thesis 5.5): no periodic spikes in the input (PD's has them, ch5_pd_noise).
# racsim finds: for the default seed, holds — max |u| (431, 327) N*m, RMS of u minus its 50 ms
#   moving average 18 N*m. Over 100 seeds (docs/thesis.md) the claim holds only with a probability:
#   14 members DIVERGE, all shortly after the 4-s payload step (4.22-4.65 s), P(diverged) = 0.14,
#   Wilson 95 % [0.085, 0.221]; of the 86 that complete, 7 exceed the old single-seed gate
#   max |u| < 600 (up to 741 N*m); the median member's max |u| is (447, 366) N*m against PD's (1183, 1009).
# Command: racsim run scenarios/thesis/ch5_present_noise.yaml -o ch5_present_noise.h5
#   over seeds (what CI checks): racsim run scenarios/thesis/ch5_present_noise.yaml --seeds 100
name: ch5_present_noise
description: "ch. 5 decentralized present scheme with sensor noise 5e-4"
duration: 10
plant: {m1: 15.91, m2: 11.36, l1: 0.432, l2: 0.432, damping: [10.8, 3.2], g0: 9.81}
trajectory:
  - cos: [{b: 1, omega: 2}]     # r1 = cos 2t
  - cos: [{b: -1, omega: 5}]    # r2 = -cos 5t
events:
  - {t: 2, param: m2, scale: 2}   # m2 doubled on [2, 4) s
  - {t: 4, param: m2, scale: 0.5}
noise: {type: uniform, q: 5e-4, qd: 5e-4, seed: 1}   # thesis: uniform, max 5e-4 (drand48)
controller:
  scheme: decentralized
  lambda: 20
  tasks:
    feedback: {period: 0.002, delay_samples: 1}
  feedback: {K1: [400, 150]}
  adaptive_feedback:
    - {Pf: 20, K3: 400, P4: 0.5}
integrator: {method: rk45, step: 0.0005}
expect:                         # over the ensemble (a plain run checks nothing here):
  ensemble:
    seeds: 100
    p_diverged: {above: 0.05, below: 0.25}   # 14 of 100: Wilson [0.085, 0.221]
    diverged_time: {min: {above: 4}}         # no member diverges before the 4-s payload step
    max_abs_u: {q50: {below: 600}, max: {above: 600}}  # median (447, 366) N*m; 7 of 86 completed above 600
