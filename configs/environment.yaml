# The environment model of the planner (the paper's "CAD model": simplified geometry).
# Shapes: box (size: full x, y, z), cylinder (size: radius, length along z), sphere (radius).
# frame: base (the robot base) or board (B_tb, placed at the board's ESTIMATED pose).
# pose: xyz in metres and rpy_deg (roll, pitch, yaw) of the shape's centre in its frame.
# attached: shapes fixed to a robot link (tools, the camera), checked against the obstacles.
obstacles:
  - {name: table, type: box, frame: base, size: [1.4, 1.2, 0.05], pose: {xyz: [0.35, 0.0, -0.025]}}
  - {name: board_housing, type: box, frame: board, size: [0.32, 0.22, 0.04],
     pose: {xyz: [0.0, 0.0, -0.02]}}
  # keep-out volumes above the top face, a little larger than what stands there
  - {name: battery_box, type: box, frame: board, size: [0.060, 0.090, 0.032],
     pose: {xyz: [0.040, -0.035, 0.016]}}
  - {name: key_in_holder, type: box, frame: board, size: [0.030, 0.020, 0.050],
     pose: {xyz: [-0.125, -0.050, 0.025]}}
  - {name: plug_start, type: box, frame: board, size: [0.022, 0.024, 0.035],
     pose: {xyz: [-0.060, 0.065, 0.0175]}}
attached:
  - {name: wrist_camera, type: box, link: panda_hand_tcp, size: [0.030, 0.095, 0.030],
     pose: {xyz: [0.065, 0.0, -0.075]}}
