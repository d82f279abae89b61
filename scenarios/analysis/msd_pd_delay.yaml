# The linear time-invariant check of racsim analyze (docs/analysis.md): the mass-spring-damper
# m y'' + d y' + k y = u under sampled PD, u_k = K1 (e'_k + lambda e_k), held (ZOH) and applied
# one sample late. Its loop z_{k+1} = L z_k with z = (y, y', u_{k-1}) is solved in closed form in
# tests/analysis/analysis_test.cpp; racsim analyze's exponents are ln|eig(L)| / T.
# Stable here (rho(L) = 0.929); K1 above ~97 (with d = k = 0: the double integrator) is not.
# Command: racsim analyze scenarios/analysis/msd_pd_delay.yaml
#          racsim bound scenarios/analysis/msd_pd_delay.yaml --param controller.feedback.K1 --lo 10 --hi 1000 --log \
#              --predict frozen --rtol 1e-6
name: msd_pd_delay
description: "mass-spring-damper under PD, 10 ms, one-sample delay"
duration: 10
plant: {type: msd, m: 1, d: 0.5, k: 2}
trajectory:
  - cos: [{b: 0.5, omega: 1}]
controller:
  scheme: pd
  lambda: 5
  tasks:
    feedback: {period: 0.01, delay_samples: 1}
  feedback: {K1: 20}
integrator: {method: rk45, step: 0.0005}
logging: {period: 0.01}
expect:
  status: completed
