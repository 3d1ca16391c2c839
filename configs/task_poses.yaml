# Relative task poses (the paper's "Rel. Task Poses", Fig. 4): tb_T_task, the hand pose that
# starts each task, in the board frame B_tb (origin at the top face's centre, x along the long
# edge, z up). The hand frame ee points its z axis out of the fingers, so "looking down" is
# rpy_deg [180, 0, yaw]; yaw turns the finger axis (ee y) about the board normal.
# xyz in metres. The TCP is the centre of the fingertip pads (11 mm above their lower edge).
approach_height: 0.06
tasks:
  # buttons: pads 2 mm above the cap top (cap top 6 mm above the face)
  button_blue:   {xyz: [-0.125, 0.070, 0.019], rpy_deg: [180.0, 0.0, 0.0]}
  button_red:    {xyz: [-0.125, 0.015, 0.019], rpy_deg: [180.0, 0.0, 0.0]}
