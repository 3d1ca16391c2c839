# Board Detector (paper Section III-C): SIFT + FLANN + homography + depth -> cam_T_board.
# Loaded by perception.detector_config.load_detector_config into DetectorConfig.
# SI units; angles in degrees only where the key says _deg.
method: refined                 # paper | refined (the default: more accurate, see benchmarks/detector.py)

# The hand pose (base frame, panda_hand_tcp) from which the board is looked for: the camera
# about 0.70 m above the table's board area, its image x along base -y, so that the whole
# placement region of configs/world.yaml is in view.
overhead:
  xyz: [0.50, 0.065, 0.68]      # m
  rpy_deg: [180.0, 0.0, -90.0]  # roll, pitch, yaw (URDF): the hand looks straight down

# The user's image of the top face (the paper's TaskBoard.png) and its printed size. Not the
# artwork file and not the simulated board's texture (configs/taskboard.png, the artwork as
# printed, configs/board_print.yaml): a photo of the board's print, captured and rectified as a
# user does it, by `rgc reference --seed 69` (one overhead capture from the pose above; the
# print found in the image, its corners fitted to its edges, rectified at 2 px/mm; see README
# "The reference image"). Seed 69 because its board lies nearest the middle of the overhead
# view (judged on the image) and is none of the benchmark's seeds 0-49. size_m must agree with
# configs/taskboard.yaml `image`.
reference:
  image: taskboard_reference.png  # 640 x 440 px
  size_m: [0.32, 0.22]          # m: along the image's width (board +x), height (board -y)
  scale: 0.5                    # resize before SIFT: 320 px wide; the print is ~280 px in the live view

sift:
  # The live image resized by this before SIFT (1: as captured). Measured on seeds 7000-7011
  # and 7100-7123 (benchmarks/detector.py, real): the refined pose error the same at 1.0, 0.75,
  # 0.7 and 0.6 (0.69, 0.68 mm; 0.12 deg: the mount's calibration error dominates), SIFT's time
  # 84 -> 40 ms at 0.7; the inliers' coverage of the print, min over the 36 views, 0.82 at 1.0,
  # 0.74 at 0.7, 0.68 at 0.6 (60 % needed: at 0.5 seed 7004 fell to 60 % and failed)
  live_scale: 0.7
  features: 0                   # 0 = keep all
  octave_layers: 3
  contrast_threshold: 0.04
  edge_threshold: 10.0
  sigma: 1.6

match:                          # FLANN k-d tree + Lowe's ratio test
  trees: 5
  checks: 32
  ratio: 0.75
  min_matches: 25               # fewer: "no board in view"

ransac:                         # cv2.findHomography, print (m) -> live image (px)
  estimator: ransac             # ransac | magsac
  reprojection_px: 3.0
  confidence: 0.999
  max_iterations: 5000
  min_inliers: 20               # fewer: "too few matches"
  min_coverage: 0.6             # inliers' convex hull / print area; less: "partial view"

depth:
  window_px: 6                  # half window: the median of a 13 x 13 patch per point
  min_valid: 0.3                # fraction of the window that must hold valid depth
  min_range: 0.1                # m
  max_range: 3.0                # m

paper:                          # the three reference points on the print, board frame
  centre_m: [0.0, 0.0]          # the print's centre = the board origin
  axis_m: [0.10, -0.09]         # m: the x point at +0.10 on x, the y point at -0.09 on y
                                # (clear of the holes and parts; negative: on the -y axis)

refined:
  plane_points: print           # print: all depth pixels on the print | inliers: only the inliers' pixels
  margin_m: 0.01                # m, depth pixels taken inside the print shrunk by this
  max_depth_samples: 6000
  plane_iterations: 100
  plane_threshold: 0.007        # m at 1 m depth (2 sigma of the D435i), scaled by z^2
  point_threshold_m: 0.002      # m, inliers farther from the fit (on raised parts) dropped
  min_plane_points: 200
  max_normal_gap_deg: 10.0      # depth plane vs the homography's own normal; more: invalid depth

# The learned method (`--method learned`, the paper's "learning-based" row of Table I): a small
# keypoint network in the spirit of DOPE, trained on frames our simulator renders (`rgc
# train-detector`, see README "The learned Board Detector"), run with OpenCV's DNN module.
learned:
  model: board_keypoints.onnx   # under configs/; its training record: board_keypoints.json
  keypoints:                    # board frame, on the top face (z = 0), m: the network's channels
    corner_mx_my: [-0.16, -0.11]  # the print's corners
    corner_px_my: [0.16, -0.11]
    corner_px_py: [0.16, 0.11]
    corner_mx_py: [-0.16, 0.11]
    centre: [0.0, 0.0]
    blue_button: [-0.125, 0.070]
    keyhole: [-0.055, -0.050]
    port: [0.0, 0.065]
    cradle: [0.040, -0.035]
    storage: [0.110, -0.045]
  input_size: [160, 120]        # px: the 640 x 480 frame resized by 1/4
  min_belief: 0.3               # a belief map's peak below this holds no keypoint
  min_keypoints: 6               # fewer: "no board"; 5 let PnP fit noise (a 6-DoF pose)
  depth: true                   # refine with the depth plane (false: PnP on colour alone)
  max_reprojection_px: 12.0     # keypoints farther from the PnP fit are dropped
