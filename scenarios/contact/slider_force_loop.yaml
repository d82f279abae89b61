# The force loop of docs/force_control.md on its own: a 2 kg carriage on a horizontal slide
# (slider.urdf, damping b = 20 N*s/m, gravity across it) pressed on a wall at x = 0.1 m of
# stiffness K_e = 1e5 N/m, under integral force control along x: u = F_d + Ki int(F_d - F) with
# F_d = 20 N, sampled at T = 2 ms, the output one sample late, the F/T sensor read at the same
# instants without delay, noise or filter. The carriage starts at the press's equilibrium,
# 0.2 mm into the wall; the first period's input is 0 (nothing computed yet), a 20 N kick.
#
# Claim: the loop is the closed form of analysis/force_loop.h, L(z) = Ki (T/2)(z+1)/(z-1) z^-1 G(z)
# with G the zero-order hold of K_e/(m s^2 + b s + K_e). Its critical integral gain (the gain
# margin) is Ki* = 12.5 1/s for these values, at w* = 220 rad/s; the continuous loop's Routh
# bound b/m = 10 1/s is 20 % low: the hold and the delay move it. Below Ki* the kick dies out,
# above it the oscillation grows until the carriage leaves the wall (|e| > 0.1 mm: diverged).
# tests/sim/serial_simulation_test.cpp runs this file at 0.98 Ki* and 1.02 Ki*. Ki here: 0.5 Ki*.
name: slider_force_loop
description: 1-DOF carriage against a spring wall, integral force control at 2 ms with one sample of delay
duration: 5
plant:
  type: serial
  urdf: slider.urdf
  tool: {link: carriage}
initial:
  q: [0.1002]
trajectory:
  - cos: [{a: 0.1002, b: 0, omega: 0}]
environment:
  plane: {point: [0.1, 0, 0], normal: [-1, 0, 0], K_e: 1e5, B_e: 0, mu: 0}
ft_sensor: {period: 0.002, delay_samples: 0}
controller:
  scheme: hybrid
  tasks:
    feedback: {period: 0.002, delay_samples: 1}
  task_space: {motion: [0, 1, 1, 1, 1, 1]}
  task_motion: {Kp: 0, Kd: 0}
  force: {F_d: [20, 0, 0, 0, 0, 0], Ki: 6}
integrator: {method: rk45, step: 0.0005}
limits: {e_max: 0.0001}
expect:
  status: completed
  # The carriage never leaves its wall (racsim: 0 losses, force error 1.23 N RMS from the start's kick).
  contact_losses: {below: 0.5}
