# The Franka Emika Panda and its hand. SI units; angles in rad unless a key says _deg.
# The model's joint position, velocity and torque limits come from its URDF (example-robot-data's
# Panda, which MuJoCo loads too, or the one a real robot serves); velocity_limit and torque_limit
# below repeat the Panda URDF's (a test checks that they agree) and the simulated actuators take
# torque_limit from here. A URDF has no acceleration or jerk limits: those below are Franka's
# datasheet values for the Panda.
arm:
  home_q: [0.0, -0.785398, 0.0, -2.356194, 0.0, 1.570796, 0.785398]
  torque_limit: [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]          # Nm
  torque_rate_limit: 1000.0                                        # Nm/s
  velocity_limit: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]   # rad/s
  acceleration_limit: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]    # rad/s^2
  jerk_limit: [7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0]  # rad/s^3
  # Reflected rotor inertia added to each joint (kg m^2); the same value goes into the
  # Pinocchio model so both agree on M(q).
  armature: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  # Holding torque of each joint's brake, engaged while no controller is active.
  brake_torque: 200.0       # Nm

hand:
  max_width: 0.08           # m, fingers fully open
  max_speed: 0.1            # m/s
  continuous_force: 70.0    # N, the largest grasp force that may be commanded
  peak_force: 140.0         # N, the finger motor's saturation
  # Position servo of the fingers during move() (gains on the finger distance).
  position_gain: 1500.0     # N/m
  velocity_gain: 10.0       # N s/m
  # Reflected inertia of the geared finger drive, kg on each finger's slide joint.
  finger_armature: 0.1
  move_force: 40.0          # N, a move() that needs more than this stalls and fails
  stall_speed: 0.002        # m/s, below this the fingers count as stopped
  # Custom fingertip pads (like the paper's 3D-printed, rubber-coated fingers): a box on
  # each finger, replacing the URDF's rubber tip; friction is sliding, torsional, rolling.
  pad:
    size: [0.0175, 0.006, 0.022]        # m: width (finger x), thickness (y), height (z)
    center_z: 0.0452                    # m, in the finger frame (the URDF tip's height)
    friction: [1.2, 0.01, 0.0002]
    condim: 6
    # Contact softness of the pads (they take precedence over the object's): a stiff rubber
    # coating. MuJoCo scales contact stiffness with the effective mass, so light parts (a
    # 23 g cell) need a short time constant to be squeezed without sinking into the pads.
    solref: [0.003, 1.0]                       # time constant s (>= 2 steps), damping ratio
    solimp: [0.99, 0.999, 0.0005, 0.5, 2.0]
