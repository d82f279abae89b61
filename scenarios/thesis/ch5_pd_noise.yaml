# Thesis chapter 5, Figures 5.5-5.6 (dashed lines): PD, K1 = diag(600, 225), with sensor noise 5e-4.
# Claim (thesis 5.5): with noise the PD input shows periodic spikes.
# racsim finds: holds — default seed: bursts about every 0.63 s up to |u| = 1384 N*m (427 without noise);
#   RMS of u minus its 50 ms moving average 138 N*m against the present scheme's 18.
# Over 100 seeds (docs/thesis.md): max |u| spreads: joint 1 827-1975 N*m (median 1183), joint 2
#   607-1666 (median 1009); no member diverges. The single-seed gate max_abs_u above 800 on both
#   joints holds for 92 of 100 members (joint 2 stays below 800 for 8): restated over the ensemble
#   as the median member's max |u| above 800 on both joints.
# Command: racsim run scenarios/thesis/ch5_pd_noise.yaml -o ch5_pd_noise.h5
#   over seeds (what CI checks): racsim run scenarios/thesis/ch5_pd_noise.yaml --seeds 100
name: ch5_pd_noise
description: "ch. 5 PD, K1 = diag(600, 225), with sensor noise 5e-4"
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
  scheme: pd
  lambda: 20
  tasks:
    feedback: {period: 0.002, delay_samples: 1}
  feedback: {K1: [600, 225]}
integrator: {method: rk45, step: 0.0005}
expect:                       # every member of the ensemble, and the ensemble:
  status: completed
  ensemble:
    seeds: 100
    p_diverged: {below: 0.05}     # 0 of 100: Wilson [0, 0.037]
    max_abs_u: {q50: {above: 800}}  # the median member: (1183, 1009) N*m; 427 without noise
