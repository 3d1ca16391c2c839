# Motion: trajectories, the joint trajectory controller, IK and the planner. SI units.
trajectory:
  # Fractions of Franka's velocity, acceleration and jerk limits (configs/robot.yaml). Chosen
  # (issue 15) a fifth under the velocity limit for the joint controller's overshoot: over a
  # whole board (benchmarks/robot_limits.py, seed 424242, real) the joints reach 0.83 of their
  # velocity limits, the torques 0.61. The motions are short (0.3-1 s), so the acceleration
  # and jerk set most of their time (0.5/0.3/0.1 before).
  velocity_scale: 0.8
  acceleration_scale: 0.6
  jerk_scale: 0.3
joint_controller:
  # Joint impedance around the trajectory, on top of feed-forward inverse dynamics.
  stiffness: [600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0]   # Nm/rad
  damping_ratio: 1.0        # D = 2 zeta sqrt(K M_ii) from the inertia at start
  # integral action while holding the trajectory's end, 1/s (K_I = rate K), limited per joint:
  # joint friction (0.15-0.85 Nm on a Panda, Gaz et al. RA-L 2019) and mass errors leave a
  # steady error K alone cannot remove (0.3 Nm at 50 Nm/rad is 6 mrad on joint 7)
  # 1/s. Measured (issue 15) with those frictions on a 0.3 rad motion (no board): the hand is
  # within 0.2 mm, still, and stays so 0.34 s after the trajectory's end at 10/s; 0.57 s at
  # 5/s (the old value), 0.65 s at 20/s and 1.31 s at 40/s, which overshoot in stick-slip.
  # Over seed 9305's board (real) the joint motions settled 0.12-0.18 s after their end where
  # 5/s took 0.24-0.28 s.
  hold_integral_rate: 10.0
  hold_integral_limit: 2.0  # Nm, above the largest friction
cartesian:
  # the line and arc controllers' hold: integral action once the set point has arrived (the
  # same friction and mass errors leave a few N at the hand: millimetres at 2000 N/m)
  hold_integral_rate: 5.0   # 1/s
  hold_integral_limit: 10.0 # N (and 1 Nm)
  hold_wait_s: 1.0          # s a line, arc or joint motion may wait at its end for the hand to
                            # arrive (the postcondition then judges where it is)
ik:
  seeds: 8                  # the current configuration, home, then random ones
  extra_seeds: 32           # more random seeds while none has converged
  max_iterations: 300
  position_tolerance: 1.0e-5   # m
  rotation_tolerance: 1.0e-4   # rad
  joint_limit_margin: 0.01     # rad kept from every joint limit
  damping: 1.0e-6
  # Where none of the seeds converged, a Franka arm gets the closed form (control.analytic_ik)
  # before the extra seeds: the present q7, then this many q7 values across joint 7's range
  # (0.1 rad apart at 60; about 1 ms a goal); 0: none.
  q7_samples: 60
planner:
  timeout: 2.0              # s
  range: 0.3                # rad, RRT-Connect's step
  check_resolution: 0.004   # fraction of the joint space's extent between motion checks
  obstacle_padding: 0.01    # m added around every environment obstacle
  joint_limit_margin: 0.01  # rad
  # A start that the padded model finds in collision (the arm stands there: the padding, or a
  # contact the last skill made) is left, straight, to the nearest of 200 random free
  # configurations within this many rad of every joint (MoveIt's FixStartStateCollision);
  # 0: refused. Seeds 9302 and 9321 (real) had stopped with a link "in collision".
  start_escape: 0.05        # rad
