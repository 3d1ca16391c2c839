# A real Franka cell (hardware/, `rgc run --robot HOST`, `rgc robot check HOST`).
# SI units; angles in rad.

# libfranka's real-time requirement: enforce (a PREEMPT_RT kernel, as Franka requires for a
# real robot) or ignore (any kernel: franka-sim, a development machine).
realtime: enforce

# Python switches threads every `switch_interval` s at most: the 1 kHz loop runs in its own
# thread and needs the GIL once a cycle, so the default 5 ms would let the tree starve it.
# Measured on 2 cores beside franka-sim with a busy main thread: 5 ms gave 834 Hz and a 5.9 ms
# worst period, 0.5 ms 886 Hz and 3.6 ms, 0.1 ms 940 Hz and 2.2 ms.
switch_interval: 0.0002     # s

# With `realtime: enforce` the 1 kHz loop's thread and the robot's link process
# (hardware/fci_link.py) run under SCHED_FIFO at this priority (1-99; 0: the normal
# scheduler), as libfranka's own control loop does: the tree's computing
# threads (the main thread, OpenCV's) then cannot keep it off a core, and it takes the GIL
# the moment the tree lets go of it. It needs the rtprio limit (README: Running on a real
# Franka); a refusal stops the robot with the reason. With `ignore` the loop keeps the normal
# scheduler: beside franka-sim on the same 2 cores a FIFO loop starved the simulated robot
# (a localize run: 337 Hz and a velocity stop, against 927 Hz at normal priority).
loop_priority: 80

# The robot's collision reflexes (libfranka set_collision_behavior): torque thresholds per
# joint and force/torque thresholds of the end effector, lower (contact flagged) and upper
# (reflex). Franka's example values for contact-rich work, raised for insertion.
collision:
  lower_torque: [20.0, 20.0, 18.0, 18.0, 16.0, 14.0, 12.0]     # Nm
  upper_torque: [40.0, 40.0, 36.0, 36.0, 32.0, 28.0, 24.0]     # Nm
  lower_force: [20.0, 20.0, 20.0, 25.0, 25.0, 25.0]            # N, Nm
  upper_force: [40.0, 40.0, 40.0, 50.0, 50.0, 50.0]            # N, Nm

# Checked on every cycle before a torque command is sent; a breach stops the controller with
# its reason and lets the robot brake. The limits themselves are the robot model's (its URDF)
# and configs/robot.yaml's torque rate; these are the fractions of them that are allowed.
guard:
  velocity_fraction: 0.95   # measured |dq| above this share of the joint's limit stops
  torque_fraction: 1.0      # commanded |tau| above this share of the joint's limit stops
  torque_rate_fraction: 1.0 # commanded |dtau/dt| above this share of the limit stops
  state_timeout: 0.5        # s without a state from the robot stops the run (a session start takes a command round trip)

# The end effector, when the robot's Desk configures none (its state reports no mass):
# the Franka Hand's default parameters in Desk. With a hand configured, the robot's own
# F_T_EE, m_ee, F_x_Cee and I_ee are used.
franka_hand:
  flange_T_ee_xyz: [0.0, 0.0, 0.1034]   # m
  flange_T_ee_yaw: -0.785398163         # rad, about the flange's z
  mass: 0.73                            # kg
  com: [-0.01, 0.0, 0.03]               # m, in the flange frame
  inertia: [0.001, 0.0025, 0.0017]      # kg m^2, diagonal about the COM

# `rgc robot check`: hold the current pose under a joint impedance for `hold_s`.
check:
  hold_s: 3.0                                             # s
  stiffness: [600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0]  # Nm/rad
  damping: [50.0, 50.0, 50.0, 20.0, 20.0, 20.0, 10.0]         # Nm s/rad
