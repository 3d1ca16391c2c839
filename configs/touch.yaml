# Touch localization (skills/touch.py): the board belief's prior, the fingertips as a probe,
# the guarded move, and the board features RefineBoard touches. SI units (m, N, s), angles
# where a key says _deg. Board-frame positions: origin at the top face's centre (task_poses).
# Loaded by skills.touch_config.load_touch_config.

# The Board Detector's 1-sigma in a real cell (the error budget of `rgc bench --error-budget`,
# with a 1-3 mm, 0.1-0.5 deg hand-eye error: 3.3 mm, 0.28 deg; README, Table I), board frame.
# The belief starts here after LocateBoard; every touch or observation narrows it.
prior:
  xyz_mm: [3.0, 3.0, 2.0]
  rpy_deg: [1.0, 1.0, 0.5]       # the tilt is the camera's weakest: a noisy depth stream
                                  # (--faults perception) leaves up to 2.3 deg

# The closed fingers as a probe, from the hand's CAD (configs/robot.yaml hand.pad: 17.5 x 6 x
# 22 mm pads whose centre is the TCP): the pads' lower edge beyond the TCP along the hand z,
# and the pads' faces from the TCP along the hand x (half their width) and y (the finger
# gap's half plus a pad's thickness). The finger bodies stand behind the pads' upper 6 mm,
# so an edge is touched with the pads' lower part only (edge depth below).
probe:
  tip: 0.0112
  half_x: 0.00875
  pad_thickness: 0.006

# The guarded move: constant speed, the observer tared once cruising, contact when the force
# the hand applies along the motion exceeds `force` for `confirm_s`.
guarded:
  speed: 0.02
  force: 4.0
  tare_s: 0.45
  confirm_s: 0.005
  stiffness: [3000.0, 150.0]      # N/m, Nm/rad: stiff, so that joint friction slows the hand little

# 1-sigma of one touch along its normal: encoder offsets (0.2-0.5 mrad at 0.6 m: 0.1-0.3 mm),
# the contact's softness and the detection's lag (10 mm/s x a few ms).
sigma:
  surface: 0.0003
  edge: 0.0004

# RefineBoard's touches, tried in order (one out of reach is skipped):
# surface: a point of the top face, touched from `clearance` above it, straight down, the
#   hand turned by yaw_deg (task_poses.yaml's convention: 0 closes the fingers along board
#   y) so that the finger bodies (25 mm out along the hand y) stay clear of the tall parts;
# edge: a point of the housing's side (its board-frame x, y on the edge line), touched
#   horizontally along -normal from `clearance` outside the edge, the pads' lower edge
#   `depth` below the top face.
# A contact more than `gate` standard deviations from the belief's prediction touched
# something else and is left out. Chosen clear of every part and hole of configs/task_poses.yaml by more than the camera's
# error plus the pad's half size, and on the sides of the board that face the robot.
clearance: 0.015
gate: 4.0
depth: 0.008
touches:
  top near left:  {kind: surface, xy: [-0.100, 0.035], yaw_deg: 0.0}
  top near right: {kind: surface, xy: [-0.090, -0.088], yaw_deg: 90.0}
  top far:        {kind: surface, xy: [0.080, 0.040], yaw_deg: 0.0}
  edge -x left:   {kind: edge, xy: [-0.160, 0.075], normal: [-1.0, 0.0]}
  edge -x right:  {kind: edge, xy: [-0.160, -0.075], normal: [-1.0, 0.0]}
  edge -y:        {kind: edge, xy: [-0.050, -0.110], normal: [0.0, -1.0]}
  edge +y:        {kind: edge, xy: [-0.050, 0.110], normal: [0.0, 1.0]}
