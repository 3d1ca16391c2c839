# The simulated cell around the robot and the board: SI units, degrees where the key says _deg.
table:
  size: [1.4, 1.2, 0.05]          # m: x, y, thickness; the top face is the plane z = 0
  center_xy: [0.35, 0.0]          # m, in the robot base frame
  friction: [0.8, 0.005, 0.0001]
# Where the task board is placed, drawn uniformly per seed: the centre of its top face (x, y)
# in the base frame and its yaw about the table normal. The yaw range may span +-180.
placement:
  x: [0.40, 0.60]
  y: [-0.20, 0.20]
  yaw_deg: [-45.0, 45.0]
settle_time: 0.3                  # s of physics before t = 0, so objects rest in their holders
