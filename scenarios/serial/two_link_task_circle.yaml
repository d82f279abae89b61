# The thesis's two-link arm as a serial plant (two_link_thesis_slotine_li.yaml: its plant, chapter
# 3's Slotine-Li with the base regressor from x_bar(0) = 0, P = 20, 2 ms single timing, m2 doubled
# from 2 s) with its reference in task space (issue 23, item 2; docs/task_space.md): the end of
# link 2 in the arm's plane, the world's x-z plane (the base turned about x). Two joints: the task
# rows are the tool's x and z. A hold, a full circle of 10 cm radius (quintic: at rest at both
# ends, peak speed 0.39 m/s), a quintic line up and in and one back, a hold.
#
# The bound: this path asks less of the arm than the thesis's joint-space case on the same arm
# and controller (r1 = cos 5t, r2 = cos 3t: peak speeds 5 and 3 rad/s, accelerations 25 and 9
# rad/s^2; here the IK's r' peaks at 1.0 and 1.1 rad/s, r'' at 4.3 and 5.0 rad/s^2), so its joint
# errors stay below that case's, max|e| = (7.07, 5.90) mrad (ch3_slotine_single_zero, the
# closed form: README), once the estimate has learnt gravity while the arm holds its first pose
# (x_bar(0) = 0: 9.4 mrad in the first 0.5 s). racsim finds: completed, max|e| after 0.5 s =
# (5.93, 5.11) mrad, the largest at the payload step (2 s); the tool within 2.5 mm of its path
# after 0.5 s, within 0.8 mm outside [2, 2.5) s (error/tool_p).
# Command: racsim run scenarios/serial/two_link_task_circle.yaml
name: two_link_task_circle
description: "the thesis's two-link arm, its tool on a circle and lines in its x-z plane (IK reference, rows x and z), ch. 3 Slotine-Li, m2 doubled from 2 s; max|e| below the joint-space case's"
duration: 8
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
  ik: {sigma_min: 0.05, q_seed: [-0.3, 1.4]}
  segments:
    - {type: hold, t0: 0, t1: 0.5, pose: {xyz: [0.60, 0, 0.25]}}
    # normal y: u = base x, w = n x u = -z; the start (angle 0) is the centre + 10 cm along x
    - {type: circle, t0: 0.5, t1: 3.5, centre: [0.50, 0, 0.25], radius: 0.1, normal: [0, 1, 0],
       angle: 6.283185307179586, scaling: quintic}
    - {type: quintic, t0: 4, t1: 5.5, to: {xyz: [0.45, 0, 0.40]}}
    - {type: quintic, t0: 6, t1: 7.5, to: {xyz: [0.60, 0, 0.25]}}
events:
  - {t: 2, param: link2.m, scale: 2}
controller:
  scheme: slotine_li
  lambda: 20
  tasks:
    feedback:    {period: 0.002, delay_samples: 1}
    feedforward: {period: 0.002, delay_samples: 1}
  feedforward: {regressor: base, x0: zero}
  adaptation: {P: 20}
  feedback: {K1: [360, 105]}
integrator: {method: rk45, step: 0.0005}
metrics: {settle_time: 0.5}
expect:
  status: completed
  max_abs_e: {below: [0.00707, 0.00590]}   # after 0.5 s: below ch3_slotine_single_zero's
