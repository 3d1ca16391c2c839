# The wrist camera: an Intel RealSense D435i on the Franka Hand, colour stream with the depth
# stream aligned to it (what realsense's `align` gives). SI units; angles in degrees where the
# key says _deg.
intrinsics:
  width: 640          # px
  height: 480         # px
  fx: 615.0           # px; fy = fx (square pixels), principal point at the image centre
# The TRUE mount of the simulated camera in the hand frame (ee = panda_hand_tcp): ee_T_cam,
# cam in OpenCV convention (z forward, x right, y down). Only the simulator reads this; the
# skills use the calibrated configs/hand_eye.yaml, as on a real robot.
mount:
  xyz: [0.065, 0.0, -0.06]     # m
  rpy_deg: [0.0, 0.0, 0.0]     # roll, pitch, yaw (URDF convention)
housing_size: [0.025, 0.09, 0.025]   # m, the camera body drawn and collided around the lens
noise:
  enabled: true
  depth:
    min_range: 0.28            # m, nearer is invalid (D435i minimum depth at 848x480)
    max_range: 3.0             # m
    baseline: 0.050            # m, stereo baseline
    focal_px: 447.0            # px, the depth imager's focal length at 848x480
    subpixel: 0.08             # px, RMS disparity error (datasheet: 0.08 typical)
    unit: 0.001                # m, quantisation of the depth stream (depth scale)
    dropout: 0.005             # fraction of pixels randomly invalid
    edge_jump: 0.015           # m, a depth jump to a neighbour larger than this is invalid
  color:
    sigma: 2.0                 # 8-bit levels, Gaussian sensor noise
    gain: 1.0                  # exposure/lighting factor applied before noise
