# The app baseline (trees/app.yaml; the paper's Table II "App" row): a program taught in
# Franka Desk at one fixed board pose. Loaded by configs.app_baseline.load_app_baseline; the
# tree's TaughtBoard skill and `rgc bench/run --placement taught|replaced` read this one file.
#
# taught: where the board stood when the person taught the app, base frame: the board frame's
# origin (the centre of its top face: configs/task_poses.yaml) and its yaw about the table
# normal. The middle of the placement region (configs/world.yaml), on the table (z: the
# housing's 40 mm, configs/taskboard.yaml). A Desk app's waypoints are all fixed in the base
# frame once the board's pose is: here they are that pose composed with the task poses.
#
# What "taught" cancels, and what it does not, under the `real` fault profile
# (configs/faults.yaml). On a real cell a person jogs the robot to each part and records what
# the encoders say, so the arm's own kinematic errors cancel on replay. In this bench none of
# the profile's errors cancel:
# - the encoder zero offsets (joint_offset_mrad 0.2-0.5, random sign) would cancel on a real
#   cell (the same arm taught and replays), but each seed here is another arm and the taught
#   pose is the board's true one, not what that arm's encoders read at the parts: they are
#   left in (at the tool over the task poses: 0.3-0.4 mm median, 0.85 mm at most; 200
#   draws through control.model's kinematics), which makes the baseline slightly
#   pessimistic. Taking them out per seed would need the simulator's true joint angles at
#   the taught poses, which no skill may read;
# - the arm's model errors (friction, masses, torque offsets, lag) show in how the
#   controllers track a motion, not in where the motion goes: a recorded waypoint would not
#   remove them either;
# - the board's tilt and mount, and the parts' places in their holders' play, are drawn per
#   placement: no teaching done once sees them (a Desk app has the same problem).
# So the tree knows only this pose and the board's geometry (task_poses.yaml), as the app
# knows only its waypoints.
#
# replaced: the placement error of a person putting the board back at the taught pose
# (`--placement replaced`): per seed, uniform in [-xy_mm, xy_mm] along the base frame's x
# and y and in [-yaw_deg, yaw_deg] about the table normal (sim.placement, on a stream of the
# seed of its own). Unverified (no public figure): a board put back against corner marks on
# the table by eye and hand, each corner within about 3 mm of its mark; the centre is then
# within +-3 mm, and two corners 0.32 m apart each 3 mm off the other way turn it by 1.1 deg.
taught:
  xyz: [0.50, 0.0, 0.04]          # m
  yaw_deg: 0.0
replaced:
  xy_mm: 3.0
  yaw_deg: 1.0
