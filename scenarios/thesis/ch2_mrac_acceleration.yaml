# Thesis chapter 2.3.2.1: MRAC by Lyapunov's method, design (i), measured acceleration (2.3.25)-(2.3.26).
#   Plant m = 1 kg, d = 0.5 N*s/m, k = 2 N/m, estimates from 0; gains k_a = 0.3, k_v = 6, k_p = 12,
#   Q = I (P from A^T P + P A = -Q), beta = 200; 1 ms task with a one-sample delay. The reference
#   model's output y_m (a sum of sines, persistently exciting) is the trajectory.
# Claim (thesis 2.3): the model-following error e = y_m - y tends to zero (Lyapunov).
# racsim finds: it decays about a hundredfold over 90 s (max |e| after 90 s ~ 5e-4 m; the residual
#   is the sampling delay's), the estimates approach (m - k_a, d, k). docs/siso.md.
# Command: racsim run scenarios/thesis/ch2_mrac_acceleration.yaml -o ch2_mrac_acceleration.h5
name: ch2_mrac_acceleration
description: "ch. 2 MRAC (Lyapunov), design (i) with acceleration"
duration: 100
plant: {type: msd, m: 1, d: 0.5, k: 2}
trajectory:
  - cos: [{b: 0.5, omega: 1}, {b: 0.3, omega: 3.7}]
controller:
  scheme: mrac
  tasks:
    control: {period: 0.001, delay_samples: 1}
  mrac: {design: acceleration, ka: 0.3, kv: 6, kp: 12, Q: 1, beta: 200, x0: [0, 0, 0]}
integrator: {method: rk45, step: 0.001}
logging: {period: 0.01}
metrics: {settle_time: 90}
expect:
  status: completed
  max_abs_e: {below: 0.002}
