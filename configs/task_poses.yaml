# Relative task poses (the paper's "Rel. Task Poses", Fig. 4): tb_T_task, the hand pose that
# does each task, in the board frame B_tb (origin at the top face's centre, x along the long
# edge, z up). The hand frame ee points its z axis out of the fingers, so "looking down" is
# rpy_deg [180, 0, yaw]; the fingers close along ee y, which yaw turns about the board normal.
# xyz in metres; the TCP is the centre of the fingertip pads (11 mm above their lower edge).
# Skills reach a pre-pose `height` above a task pose along the board normal, then approach.
approach_height: 0.06
tasks:
  # buttons: the pads 2 mm above the cap top (cap top 6 mm above the face)
  button_blue:   {xyz: [-0.125, 0.070, 0.019], rpy_deg: [180.0, 0.0, 0.0]}
  button_red:    {xyz: [-0.125, 0.015, 0.019], rpy_deg: [180.0, 0.0, 0.0]}
  # the key's bow in its holder (fingers across the 3 mm bow), and the same grip with the
  # key fully in the lock (its tip 20 mm deep, on the keyway floor)
  key:           {xyz: [-0.125, -0.050, 0.013], rpy_deg: [180.0, 0.0, 0.0]}
  keyhole:       {xyz: [-0.055, -0.050, 0.013], rpy_deg: [180.0, 0.0, 0.0]}
  # the plug's boot (12 mm across, 7-23 mm above the face when seated), gripped with the
  # pads' lower edge above the 14 mm body so that the whole pad height holds the boot
  plug_start:    {xyz: [-0.060, 0.065, 0.0195], rpy_deg: [180.0, 0.0, 0.0]}
  plug_target:   {xyz: [0.000, 0.065, 0.0195], rpy_deg: [180.0, 0.0, 0.0]}
  # the battery lid's lift tab (a fin 20 mm along board x, 4 mm thick), gripped across its
  # ends with the pads 2 mm above the lid: the hand's long side along the hinge, so that it
  # does not sweep into the board while it turns the lid
  battery_lid:   {xyz: [0.040, -0.054, 0.042], rpy_deg: [180.0, 0.0, -90.0]}
  # the cells, gripped 9 mm below their tops, fingers along board x; the same grip seated
  # in the storage holes
  battery_1:     {xyz: [0.040, -0.020, 0.0135], rpy_deg: [180.0, 0.0, -90.0]}
  battery_2:     {xyz: [0.040, -0.050, 0.0135], rpy_deg: [180.0, 0.0, -90.0]}
  storage_1:     {xyz: [0.110, -0.020, 0.0135], rpy_deg: [180.0, 0.0, -90.0]}
  storage_2:     {xyz: [0.110, -0.070, 0.0135], rpy_deg: [180.0, 0.0, -90.0]}
