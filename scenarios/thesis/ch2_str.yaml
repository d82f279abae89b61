# Thesis chapter 2.2: the self-tuning regulator on a mass-spring-damper (the thesis gives no numbers).
#   Plant m = 1 kg, d = 0.5 N*s/m, k = 2 N/m; the regulator starts from the ZOH model of a wrong
#   nominal plant (m = 2, d = 1, k = 1) and runs at 10 ms with no delay (the discrete design of 2.2:
#   u_i acts from t_i). Steps through a reference model, then a sine: persistently exciting.
# Claim (thesis 2.2): RLS (2.2.12)-(2.2.13) identifies the ZOH-equivalent model (2.2.2) and the
#   one-step-ahead law (2.2.21) tracks r; the input weight lambda moves the closed-loop poles (2.2.24)
#   from the zeros of b (lambda = 0) toward the plant's poles (lambda large).
# racsim finds: see docs/siso.md (estimates to the exact ZOH coefficients; max |e| after the first
#   second 1.1 mm at lambda = 1e-9; the first second, identifying from the wrong nominal model,
#   takes inputs up to 3.8 kN).
# Command: racsim run scenarios/thesis/ch2_str.yaml -o ch2_str.h5
name: ch2_str
description: "ch. 2 self-tuning regulator, mass-spring-damper, lambda = 1e-9"
duration: 20
plant: {type: msd, m: 1, d: 0.5, k: 2}
trajectory:
  - steps:
      - {amplitude: 1, t0: 0.5, kappa1: 4, kappa2: 4}
      - {amplitude: -1.5, t0: 6, kappa1: 4, kappa2: 4}
    cos: [{b: 0.2, omega: 2}]
controller:
  scheme: str
  tasks:
    control: {period: 0.01, delay_samples: 0}
  str:
    lambda: 1e-9
    # ZOH model of the nominal plant m = 2, d = 1, k = 1 at 10 ms (racsim's model::zoh_arma)
    theta0: [1.9949626041924222, -0.99501247919268254, 2.495828140620645e-05, 2.4916718854036399e-05]
    Psi0: 1e6
integrator: {method: rk45, step: 0.001}
metrics: {settle_time: 1}
expect:
  status: completed
  max_abs_e: {below: 0.01}
