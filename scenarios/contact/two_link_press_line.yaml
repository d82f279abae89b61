# Issue 23, item 5: the press of puma560_hybrid_press_circle.yaml on the thesis's two-link arm, in
# its plane (two_link_task_circle.yaml's plant: the base turned about x, so the arm moves in the
# world's x-z plane, gravity along -z). A table z = 0.10 m (K_e = 1e5 N/m, B_e = 100 N*s/m,
# mu = 0.2). The tool (the end of link 2) approaches it in motion control, presses 20 N along its
# normal from 1.5 s, slides 0.2 m along it (x 0.65 -> 0.45 m, a quintic over [2.5, 4.5] s, peak
# 0.19 m/s) and lifts off at 5 s in motion control again; u = J^T F + g(q) (hybrid; the gravity
# compensation exact, P = 0). Task path (task_trajectory, rows x and z): 1 mm above the surface
# while pressed, so the force loop brings the tool down on its damping (20 N / Kd = 2.5 cm/s).
#
# The selection. Two joints move the tool in the x-z plane only: of the six directions of the task
# frame (the base's axes), J's rows y, rx and rz are zero, and ry (the tool's angle, q1 + q2) is
# fixed by x and z. So one force direction, z (the normal), and one motion direction, x (along the
# surface); y, rx, ry, rz are neither: selected as motion (motion: 1; as force they would be the
# same, F_d = 0) with zero gains (Kp = Kd = 0), so nothing is commanded there. y, rx and rz could
# take any gain (J^T maps them to no torque), but a gain on ry would ask the two joints for a
# tool angle the x-z reference has already fixed, and pull x and z off their targets.
#
# Gains. Along z the arm's task-space inertia (J^-T M J^-1)_zz is 20.7 to 28.7 kg on the line and
# the drives' damping (J^-T B J^-1)_zz 35 to 64 N*s/m. With Kd = 800 N*s/m of active damping, the
# closed form of analysis/force_loop.h (integral action alone: m = 20.7 / 28.7 kg, b = 835 N*s/m,
# K_e = 1e5, B_e = 100, T = 2 ms, one sample of delay) puts the critical Ki at 41.8 / 30.8 1/s:
# Ki = 20 is inside. Kf = 1. Motion: Kp = 1e4 N/m, Kd = 600 N*s/m on x and z (omega ~ 19-27 rad/s).
# F/T sensor at 2 ms, no delay, no noise, no filter (the closed form's assumptions); the controller
# at 2 ms with one sample of delay, as the thesis's.
#
# Claim (racsim at 768134e, this file): completed; touch at 1.526 s, impact peak 45.9 N (the Kf and
# integral share built up over the free descent); the static press 20.00 N on [2, 2.5) s; on the
# slide, [2.5, 5) s, the force error is 0.34 N RMS and 0.8 N at most and the tangential friction
# mu F_n = 4 N; the tool within 1.6 mm of its x path (error/tool_p); one contact loss, the lift-off,
# at 5.02 s. tests/sim/contact_scenarios_test.cpp checks an independent fact of it: at rest on the
# table (2.5 s) the static balance J(q)^T F = g(q) + B q' - u with the arm's closed-form J and g
# gives the logged contact force (to 2e-3 N) and the 20 N asked (to 0.01 N), at the pose z = 0.10 -
# F/K_e. The joint errors: max |e| = (6.3, 5.0) mrad, the tool's 1.6 mm in x and up to 2.4 mm in z
# (1.2 mm while pressed: the reference stays above the surface) over sigma_min(J) >= 0.235 m; the
# expect below bounds them by 12 mrad (2.9 mm / 0.235 m).
# Command: racsim run scenarios/contact/two_link_press_line.yaml -o two_link_press_line.h5
#          scripts/contact_stats.py two_link_press_line.h5 --target 20 --window 2.5 5 --static 2 2.5 --impact 1.5 2
name: two_link_press_line
description: "the thesis's two-link arm in its x-z plane, hybrid position/force control: approach a table, press 20 N along its normal, slide 0.2 m along it, lift off"
duration: 6.5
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
  tool: {link: link2}   # the end of link 2
task_trajectory:
  components: [x, z]
  ik: {sigma_min: 0.05, q_seed: [-0.5, 1.4]}
  segments:
    - {type: hold, t0: 0, t1: 0.5, pose: {xyz: [0.65, 0, 0.20]}}
    - {type: quintic, t0: 0.5, t1: 1.5, to: {xyz: [0.65, 0, 0.101]}}
    - {type: quintic, t0: 2.5, t1: 4.5, to: {xyz: [0.45, 0, 0.101]}}
    - {type: quintic, t0: 5, t1: 6, to: {xyz: [0.45, 0, 0.20]}}
environment:
  plane: {point: [0.5, 0, 0.10], normal: [0, 0, 1], K_e: 1e5, B_e: 100, mu: 0.2, slip_velocity: 0.001}
ft_sensor: {period: 0.002, delay_samples: 0}
controller:
  scheme: hybrid
  tasks:
    feedback: {period: 0.002, delay_samples: 1}
  task_space:
    motion: [1, 1, 1, 1, 1, 1]
    phases:
      - {t: 1.5, motion: [1, 1, 0, 1, 1, 1]}
      - {t: 5, motion: [1, 1, 1, 1, 1, 1]}
  task_motion:
    Kp: [10000, 0, 10000, 0, 0, 0]
    Kd: [600, 0, 600, 0, 0, 0]
  force:
    F_d: [0, 0, -20, 0, 0, 0]
    Kf: 1
    Ki: 20
    Kd: [0, 0, 800, 0, 0, 0]
integrator: {method: rk45, step: 0.0005}
expect:
  status: completed
  max_abs_e: {below: [0.012, 0.012]}   # |e| <= |tool error| / sigma_min(J): 2.9 mm / 0.235 m
  # The contact (sim/metrics.h, t >= 0 with the impact): racsim 1.98 N RMS, 1 loss (the lift-off).
  force_error_rms: {below: 2.5}
  contact_losses: {below: 1.5}
