# An analytic case for racsim tune (docs/design.md): one revolute joint about the
# vertical axis (no gravity torque), a pure inertia J = 1 kg m^2, held at r = 0
# from q(0) = 0.1 rad by the PD law u = K1 (e' + lambda e), sampled at 0.1 ms
# without delay (close to the continuous law).
# The closed loop is e'' + K1 e' + K1 lambda e = 0, and the PD structure holds the
# LQR law of the double integrator, so the quadratic index
#   J = int (e^2 + R u^2) dt
# is least at K1 = sqrt(2) R^(-1/4), lambda = R^(-1/4)/sqrt(2), where
# J* = sqrt(2) R^(1/4) e(0)^2 (continuous time). R = 1e-4: K1 = 14.142 N*m*s/rad,
# lambda = 7.0711 1/s, J* = 1.4142e-3 rad^2*s.
# Command: racsim tune scenarios/design/pd_double_integrator.yaml --objective quadratic --R 1e-4 \
#   --param 'controller.feedback.K1=log(1,1000)' --param 'controller.lambda=log(0.1,100)' -o pd.h5
name: pd_double_integrator
description: "one inertia under PD, for the tuner's known optimum"
duration: 4
plant:
  type: serial
  g0: 9.81
  dh:
    - [0, 0, 0]
  links:
    - {m: 1, r: [0, 0, 0], I: [0.5, 0.5, 1, 0, 0, 0]}   # a disc on the axis: J = 1 kg m^2
trajectory:
  - cos: [{a: 0, b: 0, omega: 1}]
initial: {q: [0.1]}
controller:
  scheme: pd
  lambda: 20
  tasks:
    feedback: {period: 0.0001, delay_samples: 0}
  feedback: {K1: 100}
integrator: {method: rk4, step: 0.0001}
