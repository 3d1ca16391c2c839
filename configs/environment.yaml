# The environment model of the planner (the paper's "CAD model": simplified geometry).
# Shapes: box (size: full x, y, z), cylinder (size: radius, length along z), sphere (radius).
# frame: base (the robot base) or board (B_tb, placed at the board's ESTIMATED pose).
# pose: xyz in metres and rpy_deg (roll, pitch, yaw) of the shape's centre in its frame.
# attached: shapes fixed to a robot link (tools, the camera, a part held in the hand), checked
# against the obstacles; their pose is in the link's frame (panda_hand_tcp: z out of the
# fingers, the fingers closing along y, origin at the centre of the fingertip pads).
#
# World state: every shape has a unique name and `active` (default true): whether it is there
# when a run starts. The skill UpdateWorld (`add: [names]`, `remove: [names]`) switches shapes
# on and off as the tree changes the board, for obstacles and attached shapes alike (attach a
# part to the hand by adding it, detach it by removing it); the planner then keeps out of what
# is there now. A name that no shape has is refused when the tree is loaded. The planner pads
# obstacles (motion.yaml planner.obstacle_padding), not attached shapes.
obstacles:
  - {name: table, type: box, frame: base, size: [1.4, 1.2, 0.05], pose: {xyz: [0.35, 0.0, -0.025]}}
  - {name: board_housing, type: box, frame: board, size: [0.32, 0.22, 0.04],
     pose: {xyz: [0.0, 0.0, -0.02]}}
  # keep-out volumes above the top face, a little larger than what stands there
  - {name: battery_box, type: box, frame: board, size: [0.060, 0.090, 0.032],
     pose: {xyz: [0.040, -0.035, 0.016]}}
  # the closed lid's lift tab (a fin 20 x 4 mm, 18 mm high: its top 46 mm above the face,
  # 14 mm above battery_box): the trees remove it when the lid opens (lid_open holds it then)
  - {name: lid_tab, type: box, frame: board, size: [0.024, 0.008, 0.020],
     pose: {xyz: [0.040, -0.054, 0.038]}}
  - {name: key_in_holder, type: box, frame: board, size: [0.030, 0.020, 0.050],
     pose: {xyz: [-0.125, -0.050, 0.025]}}
  - {name: plug_start, type: box, frame: board, size: [0.022, 0.024, 0.035],
     pose: {xyz: [-0.060, 0.065, 0.0175]}}
  # -- what the tasks put there (off at the start; the trees add them) --
  # The open battery lid, standing past vertical about its hinge (board [0.040, 0, 0.0255],
  # axis -x; 108 deg at the end of the tree's arc, 110 deg at its stop once let go): a box in
  # the lid's own frame turned 110 deg, around the 40 x 70 x 3 mm plate, the latch and its
  # 18 mm tab (which now points towards board +y, away from the cells), 2-3 mm beyond them on
  # every side, so that it holds the lid from 108 to 112 deg. Lid frame (x along the hinge,
  # y from the hinge to the front edge at -0.070, z out of the lid's top face): x +-0.022,
  # y -0.076..0.002, z -0.005..0.023. The hinge pin and its posts stay inside battery_box.
  - {name: lid_open, type: box, frame: board, active: false, size: [0.044, 0.078, 0.028],
     pose: {xyz: [0.040, 0.0211, 0.0572], rpy_deg: [-110.0, 0.0, 0.0]}}
  # the key turned in the lock: its bow (20 mm wide, now along board y; 24 mm high) and a
  # margin, as key_in_holder is for the key in its holder
  - {name: key_in_lock, type: box, frame: board, active: false, size: [0.012, 0.030, 0.034],
     pose: {xyz: [-0.055, -0.050, 0.017]}}
  # the plug seated in the target port (the same volume as plug_start; both are named as the
  # task poses of configs/task_poses.yaml, so that a tree that moves the plug from `from` to
  # `to` can remove "${from}" and add "${to}")
  - {name: plug_target, type: box, frame: board, active: false, size: [0.022, 0.024, 0.035],
     pose: {xyz: [0.000, 0.065, 0.0175]}}
  # a cell in a storage hole: 22.5 mm of the 14.5 mm cell stand above the face
  - {name: cell_in_storage_1, type: cylinder, frame: board, active: false, size: [0.0095, 0.026],
     pose: {xyz: [0.110, -0.020, 0.013]}}
  - {name: cell_in_storage_2, type: cylinder, frame: board, active: false, size: [0.0095, 0.026],
     pose: {xyz: [0.110, -0.070, 0.013]}}
attached:
  - {name: wrist_camera, type: box, link: panda_hand_tcp, size: [0.030, 0.095, 0.030],
     pose: {xyz: [0.065, 0.0, -0.075]}}
  # -- a part held in the fingers (off at the start; add it after the grasp, remove it when
  # let go). Its extent along the tool z: from the part's top (-) to its bottom (+), as the
  # trees' grips hold it.
  # the key by its bow (pads 13 mm above the shoulder's face): bow 20 x 3 mm, blade 22 mm below
  - {name: key_in_hand, type: box, link: panda_hand_tcp, active: false,
     size: [0.024, 0.006, 0.046], pose: {xyz: [0.0, 0.0, 0.011]}}
  # the plug by its boot (pads 19.5 mm above the port's face): boot and 22 mm body below
  - {name: plug_in_hand, type: box, link: panda_hand_tcp, active: false,
     size: [0.014, 0.016, 0.040], pose: {xyz: [0.0, 0.0, 0.0155]}}
  # an AA cell (50.5 mm long, 14.5 mm across) gripped 9 mm below its top
  - {name: cell_in_hand, type: cylinder, link: panda_hand_tcp, active: false,
     size: [0.008, 0.052], pose: {xyz: [0.0, 0.0, 0.0165]}}
