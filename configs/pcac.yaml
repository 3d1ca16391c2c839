# Parameterizable Compliant Assembly Controller (paper Algorithm 2), one entry per task.
#
# Six-axis values are given per axis of the TASK FRAME — x, y, z (N, N/m) and rx, ry, rz (Nm,
# Nm/rad) — as a mapping (missing axes keep the default) or as a list of six. As in the paper,
# an axis is force-controlled (PID on the contact force) when its stiffness is 0, and
# stiffness-controlled (Cartesian impedance) otherwise; an axis may not have both a stiffness
# and a desired force. The task frame is the hand frame at controller start turned by
# frame_rpy_deg.
#
# One owner for each force: this file holds every task's desired forces and torques. A skill
# parameter that names one (PressButton force, Turn torque, PullOut force) replaces it on its
# one axis only when a tree sets it; left out, the value here is used. `rgc validate` refuses
# a tree that names a task not listed here, or sets a force on an axis that the task controls
# by stiffness (where it would be dead).
#
# force is what the hand applies to the environment (+z of the hand frame points out of the
# fingers, into the part). Gains: force_kp (1), force_ki (1/s), force_kd (s); stiffness (N/m,
# Nm/rad) and stiffness_i (N/(m s), Nm/(rad s)). Damping is critically damped per axis from the
# Cartesian inertia at start, D = 2 zeta sqrt(K Lambda); force axes get free_damping.
defaults:
  frame_rpy_deg: [0.0, 0.0, 0.0]
  stiffness: {x: 1500.0, y: 1500.0, z: 1500.0, rx: 80.0, ry: 80.0, rz: 80.0}
  stiffness_i: {x: 0.0, y: 0.0, z: 0.0, rx: 0.0, ry: 0.0, rz: 0.0}
  damping_ratio: 1.0
  # damping of the force-controlled axes: against a stiff stop (a button bottoming out) too
  # little lets the force loop chatter on and off the contact
  free_damping: {x: 100.0, y: 100.0, z: 100.0, rx: 1.0, ry: 1.0, rz: 1.0}
  force: {x: 0.0, y: 0.0, z: 0.0, rx: 0.0, ry: 0.0, rz: 0.0}
  force_kp: {x: 0.5, y: 0.5, z: 0.5, rx: 0.5, ry: 0.5, rz: 0.5}
  force_ki: {x: 8.0, y: 8.0, z: 8.0, rx: 8.0, ry: 8.0, rz: 8.0}
  force_kd: {x: 0.005, y: 0.005, z: 0.005, rx: 0.0, ry: 0.0, rz: 0.0}
  force_integral_limit: {x: 40.0, y: 40.0, z: 40.0, rx: 3.0, ry: 3.0, rz: 3.0}
  # the hand's speed along a force-controlled axis where its push has faded out (from 0.8 of
  # it), m/s and rad/s: a force loop on something that gives way speeds on (seed 9302's key
  # turned at 2.97 rad/s, joint 7 at 1.14 of its limit). 2 rad/s about the tool axis is 0.77
  # of joint 7's limit; 0.5 m/s is twice the fastest line (no force task came near it)
  speed_limit: {x: 0.5, y: 0.5, z: 0.5, rx: 2.0, ry: 2.0, rz: 2.0}
  derivative_cutoff_hz: 20.0
  wiggle:
    enabled: false          # the paper's insertionTask flag
    frequency_hz: 2.0
    amplitude_deg: 1.0
    phase_deg: 90.0         # ry lags rx by this: a circular wobble
  nullspace_stiffness: 10.0  # Nm/rad towards the posture at start
  nullspace_damping: 2.0     # Nm s/rad
  bias_window_s: 0.05        # the observer settles and is tared before force control starts

tasks:
  hold: {}
  press_button:
    # the estimate also holds the joints' friction: a real arm pressing at an estimated 10 N
    # stalled with the cap 1.6 of its 4 mm down (5.2 N bottoms it out; seed 9002, real)
    stiffness: {z: 0.0}
    force: {z: 16.0}
  insert_key:
    stiffness: {z: 0.0}
    force: {z: 6.0}
    # the way down at 6 N (trees/tasks/key.yaml) no faster than the 3 N push came down
    # (3 N over free_damping): landing on the cylinder at up to 60 mm/s, the key slid 0.7 mm
    # up in the fingers and ended short of the tumbler (seeds 9413, 9421)
    speed_limit: {z: 0.03}
    wiggle: {enabled: true, frequency_hz: 2.0, amplitude_deg: 1.5}
  turn_key:
    # keep pressing the key home while turning: the tumbler lets go only past 19 of 20 mm
    # rz: the turning torque's size, Nm (Turn gives it the sign of its angle)
    stiffness: {z: 0.0, rz: 0.0}
    force: {z: 6.0, rz: 1.0}
  insert_plug:
    # the latch's teeth need about 6 N to ride over into the seat (taskboard.yaml ethernet.latch)
    stiffness: {z: 0.0}
    force: {z: 14.0}
    wiggle: {enabled: true, frequency_hz: 2.0, amplitude_deg: 1.0}
  pull_out:
    # the plug's latch lets go at about 13 N (taskboard.yaml ethernet.latch): pull harder
    stiffness: {z: 0.0}
    force: {z: -25.0}
  insert_battery:
    stiffness: {z: 0.0}
    force: {z: 8.0}
    wiggle: {enabled: true, frequency_hz: 2.0, amplitude_deg: 1.0}
