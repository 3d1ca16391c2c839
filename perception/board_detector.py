"""The Board Detector: the task board's 6-D pose from one RGB-D frame (paper Section III-C).

SIFT features of the live image are matched to the reference image of the board's top face
(FLANN, Lowe's ratio test) and a homography from the print (board x, y in metres) to the live
image is fitted by RANSAC. Then, by ``method``:

- ``paper``: the print's centre and two points on its +x and +y axes are mapped into the live
  image; their depths (a robust mean of the valid pixels around each) give three 3-D points;
  the axes are their differences, z = x × y, and the nearest rotation to [x y z] is the
  board's orientation; the centre point gives the translation.
- ``refined``: a robust plane is fitted to the depth pixels inside the print (RANSAC then
  least squares, so parts standing on the board and holes fall out), giving the board's
  normal and distance; the rays of all homography inliers are cut with that plane and a
  rigid in-plane fit (2-D Kabsch) of the reference points to those cuts gives the in-plane
  rotation and the translation, with inliers on raised parts rejected and refitted.
- ``learned`` (the paper's learning-based comparison, DOPE-style; perception.
  learned_keypoints): no SIFT. A keypoint network's belief maps give the print's corners and
  a few board features in the image; planar PnP on them (IPPE, then Levenberg-Marquardt,
  outlying keypoints dropped) gives the pose, and with ``learned.depth`` the refined method's
  depth plane and in-plane fit replace PnP's depth and tilt, which are its weak part.

All give ``cam_T_board``; the pose in the base frame is the paper's eq. (1),
``base_T_board = base_T_ee (at capture) @ ee_T_cam (calibrated) @ cam_T_board``.
A failure raises ``DetectionError`` with a ``reason`` a skill can act on (move and retry).

Two cameras' worth of geometry meet in one RGB-D frame. Colour is formed by the real lens:
with a calibrated ``CameraModel`` (configs/camera_calibration.yaml) the SIFT keypoints are
undistorted to ideal pixels of the calibrated K, and the homography, its pose and every ray
use that K. Depth is aligned by the camera's SDK with the intrinsics it REPORTS
(``frame.intrinsics``): a point seen at an ideal colour pixel is looked up in the depth image
where the reported K projects its ray (``K_reported @ K_calibrated⁻¹``), and depth pixels are
back-projected with the reported K. Without a model, both are the frame's intrinsics.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from enum import StrEnum

import cv2
import numpy as np
from numpy.typing import NDArray

from configs.errors import AssetError, RgcError
from perception.camera_model import CameraModel
from perception.detector_config import DetectorConfig, Method
from perception.geometry import (
    Plane,
    backproject,
    fit_plane,
    nearest_rotation,
    polygon_area,
    procrustes_2d,
    rays,
    valid_depth,
    window_depth,
)
from perception.interfaces import RgbdFrame
from perception.learned_keypoints import KeypointNetwork

Arr = NDArray[np.float64]


class Reason(StrEnum):
    """Why a detection failed; each suggests what the caller can do about it."""

    NO_BOARD = "no_board"  # hardly a feature of the print in view: look elsewhere
    TOO_FEW_MATCHES = "too_few_matches"  # matches disagree: blur, glare, a poor view
    DEGENERATE_HOMOGRAPHY = "degenerate_homography"  # mirrored, collapsed or wild fit
    PARTIAL_VIEW = "partial_view"  # the print is half occluded or out of view: re-centre
    INVALID_DEPTH = "invalid_depth"  # no usable depth where the print is: move, retry


class DetectionError(RgcError):
    """The board could not be localised in this frame.

    Attributes:
        reason: the cause, a ``Reason``.
        estimate: a rough ``base_T_board`` from the homography when one exists (for a
            partial view: where to look again), else ``None``.
    """

    def __init__(self, reason: Reason, message: str, estimate: Arr | None = None) -> None:
        self.reason = reason
        self.estimate = estimate
        super().__init__(f"board detection failed ({reason.value}): {message}")


@dataclass(frozen=True)
class Detection:
    """One localisation of the task board.

    Attributes:
        base_T_board: board frame B_tb in the robot base (eq. 1), m.
        cam_T_board: board frame in the camera frame, m.
        method: ``paper``, ``refined`` or ``learned``.
        n_matches: SIFT matches that passed the ratio test (learned: keypoints found).
        n_inliers: matches consistent with the homography (learned: with the PnP fit).
        coverage: fraction of the print's area spanned by the inliers (convex hull; learned:
            the print's share inside the image, by the fitted pose).
        time_s: wall time of ``detect``, s.
        homography: 3x3, print (board x, y in m) to ideal pixels of the colour camera's
            (calibrated) K: the live image's pixels when the lens has no distortion.
        live_px: inlier keypoints in the live image (N, 2), px, as the lens formed them.
        board_xy: the same keypoints on the print, board frame (N, 2), m.
    """

    base_T_board: Arr
    cam_T_board: Arr
    method: Method
    n_matches: int
    n_inliers: int
    coverage: float
    time_s: float
    homography: Arr
    live_px: Arr
    board_xy: Arr


def print_corners(size_m: tuple[float, float], margin: float = 0.0) -> Arr:
    """The print's corners (4, 2) in the board frame, m, counter-clockwise from (-x, -y)."""
    hx, hy = size_m[0] / 2 - margin, size_m[1] / 2 - margin
    return np.array([[-hx, -hy], [hx, -hy], [hx, hy], [-hx, hy]])


def homography_problem(H: Arr, size_m: tuple[float, float], width: int, height: int) -> str | None:
    """Why the homography (print, m -> image, px) cannot come from a view of the print's
    front, or ``None`` if it can: not finite, the print behind the camera, mirrored or
    self-crossing, or an absurd size in a ``width`` x ``height`` image."""
    if not np.all(np.isfinite(H)) or abs(np.linalg.det(H)) < 1e-300:
        return "the homography is not finite or singular"
    corners = np.column_stack([print_corners(size_m), np.ones(4)]) @ H.T
    if np.any(corners[:, 2] * np.sign(corners[0, 2]) <= 0):
        return "the print would reach behind the camera"
    px = corners[:, :2] / corners[:, 2:]
    # Seen from its front, the print's +x then +y turn clockwise in the image (v down).
    e = np.roll(px, -1, axis=0) - px
    f = np.roll(e, -1, axis=0)
    if not np.all(e[:, 0] * f[:, 1] - e[:, 1] * f[:, 0] < 0):
        return "the print maps to a mirrored or self-crossing quadrilateral"
    area = polygon_area(px)
    if area < 1e-3 * width * height:
        return f"the print would cover only {area:.0f} px²"
    if area > 25.0 * width * height:
        return f"the print would cover {area / (width * height):.0f} images"
    return None


def print_in_view(H: Arr, size_m: tuple[float, float], width: int, height: int) -> float:
    """The share of the print's image (homography ``H``, print m -> px) that lies inside a
    ``width`` x ``height`` image."""
    quad = cv2.perspectiveTransform(print_corners(size_m).reshape(-1, 1, 2), H).reshape(-1, 2)
    full = polygon_area(quad)
    if full <= 0.0:
        return 0.0
    image = np.array([[0, 0], [width, 0], [width, height], [0, height]], dtype=np.float32)
    inside, _ = cv2.intersectConvexConvex(quad.astype(np.float32), image)
    return float(inside) / full


@dataclass(frozen=True)
class _Pinholes:
    """The colour camera's K (calibrated: rays, homography) and the K the depth image is
    aligned with (reported), and the map from ideal colour pixels to depth pixels."""

    K: Arr
    K_depth: Arr

    def to_depth(self, uv: Arr) -> Arr:
        """Depth-image pixels (N, 2) of the rays through ideal colour pixels ``uv`` (N, 2)."""
        if np.array_equal(self.K, self.K_depth):
            return uv
        A = self.K_depth @ np.linalg.inv(self.K)  # both pinholes: an affine map
        return uv @ A[:2, :2].T + A[:2, 2]


class BoardDetector:
    """Localises the task board in RGB-D frames against the reference image.

    Args:
        config: configs/detector.yaml; its reference image is read and its SIFT features
            computed once, here.

    Raises:
        AssetError: the reference image cannot be read or has no features.
    """

    def __init__(self, config: DetectorConfig) -> None:
        self.config = config
        s = config.sift
        self._sift = cv2.SIFT_create(
            nfeatures=s.features,
            nOctaveLayers=s.octave_layers,
            contrastThreshold=s.contrast_threshold,
            edgeThreshold=s.edge_threshold,
            sigma=s.sigma,
            # OpenCV's default upscaling (pixel x to 2x + 0.5) puts every keypoint 0.25 px
            # right of and below its true place: 0.3 mm on the board at 0.7 m.
            enable_precise_upscale=True,
        )
        m = config.match
        self._matcher = cv2.FlannBasedMatcher(
            {"algorithm": 1, "trees": m.trees},  # FLANN_INDEX_KDTREE
            {"checks": m.checks},
        )
        self._network: KeypointNetwork | None = None
        self._load_reference()

    def _load_reference(self) -> None:
        path = self.config.reference_path
        img = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
        if img is None:
            raise AssetError(f"cannot read the reference image {path}")
        h, w = img.shape
        scale = self.config.reference.scale
        if scale < 1.0:
            img = cv2.resize(img, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
        kps, desc = self._sift.detectAndCompute(img, None)
        if desc is None or len(kps) < self.config.match.min_matches:
            raise AssetError(f"the reference image {path} has too few SIFT features")
        sh, sw = img.shape
        px = np.array([k.pt for k in kps], dtype=float)
        # Pixel centres sit at integer coordinates: texture coordinate 0..1 spans -0.5..n-0.5.
        tu = (px[:, 0] + 0.5) / sw
        tv = (px[:, 1] + 0.5) / sh
        sx, sy = self.config.reference.size_m
        self._ref_xy = np.column_stack([(tu - 0.5) * sx, (0.5 - tv) * sy])
        self._ref_desc = desc.astype(np.float32)
        self._matcher.add([self._ref_desc])
        # the k-d trees are randomised here too, from OpenCV's global generator: seeded, so
        # that a detector is the same whatever the process did before (0 is the generator's
        # state in a fresh process: the same trees as ever)
        cv2.setRNGSeed(0)
        self._matcher.train()
        self.reference_size_px = (w, h)
        self.reference_features = len(kps)

    # -- the pipeline --------------------------------------------------------------------
    def detect(
        self,
        frame: RgbdFrame,
        ee_T_cam: Arr,
        method: Method | None = None,
        camera: CameraModel | None = None,
    ) -> Detection:
        """The board's pose in ``frame``.

        Args:
            frame: an RGB-D capture with the hand pose at capture time.
            ee_T_cam: the CALIBRATED camera mount (configs/hand_eye.yaml).
            method: ``paper``, ``refined`` or ``learned``; the config's default if ``None``.
            camera: the CALIBRATED colour camera (configs/camera_calibration.yaml); ``None``:
                the intrinsics the frame reports, no distortion (an uncalibrated camera).
        Raises:
            DetectionError: with the reason (no board, too few matches, degenerate
                homography, partial view, invalid depth).
        """
        t0 = time.perf_counter()
        # FLANN's randomised trees draw from OpenCV's global generator: seed it, so that a
        # detection depends only on the frame (not on what the process detected before)
        cv2.setRNGSeed(0)
        method = method or self.config.method
        if method not in ("paper", "refined", "learned"):
            raise ValueError(f"unknown method {method!r}; expected 'paper', 'refined' or 'learned'")
        model = camera or CameraModel.pinhole(frame.intrinsics)
        pinholes = _Pinholes(model.K, frame.intrinsics.K)
        if method == "learned":
            return self._learned(frame, ee_T_cam, model, pinholes, t0)
        K = pinholes.K
        raw_px, board_xy, n_matches = self._match(frame.rgb)
        live_px = model.undistort_px(raw_px)
        H, inl = self._homography(live_px, board_xy, n_matches)
        raw_px, live_px, board_xy = raw_px[inl], live_px[inl], board_xy[inl]
        w, h = frame.intrinsics.width, frame.intrinsics.height
        problem = homography_problem(H, self.config.reference.size_m, w, h)
        if problem is not None:
            raise DetectionError(Reason.DEGENERATE_HOMOGRAPHY, problem)
        cam_T_rough = self._homography_pose(H, K)
        rough = None if cam_T_rough is None else frame.base_T_ee @ ee_T_cam @ cam_T_rough
        coverage = self._coverage(board_xy)
        if coverage < self.config.ransac.min_coverage:
            raise DetectionError(
                Reason.PARTIAL_VIEW,
                f"the {len(board_xy)} inliers span {coverage:.0%} of the print (at least "
                f"{self.config.ransac.min_coverage:.0%} needed): the board is partly occluded "
                "or out of view",
                rough,
            )
        if method == "paper":
            cam_T_board = self._paper(H, pinholes, frame.depth)
        else:
            cam_T_board = self._refined(H, pinholes, frame.depth, live_px, board_xy, cam_T_rough)
        base_T_board = frame.base_T_ee @ ee_T_cam @ cam_T_board
        return Detection(
            base_T_board=base_T_board,
            cam_T_board=cam_T_board,
            method=method,
            n_matches=n_matches,
            n_inliers=len(board_xy),
            coverage=coverage,
            time_s=time.perf_counter() - t0,
            homography=H,
            live_px=raw_px,
            board_xy=board_xy,
        )

    def _match(self, rgb: NDArray[np.uint8]) -> tuple[Arr, Arr, int]:
        """Ratio-test matches: live pixels and the matched reference points on the print."""
        gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
        h, w = gray.shape
        scale = self.config.sift.live_scale
        if scale < 1.0:
            gray = cv2.resize(gray, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
        kps, desc = self._sift.detectAndCompute(gray, None)
        need = self.config.match.min_matches
        if desc is None or len(kps) < 2:
            raise DetectionError(
                Reason.NO_BOARD,
                f"no board in view: no features in the image ({need} matches needed)",
            )
        pairs = self._matcher.knnMatch(desc.astype(np.float32), k=2)
        ratio = self.config.match.ratio
        good = [p[0] for p in pairs if len(p) == 2 and p[0].distance < ratio * p[1].distance]
        if len(good) < need:
            raise DetectionError(
                Reason.NO_BOARD,
                f"no board in view: {len(good)} features match the reference "
                f"(at least {need} needed)",
            )
        live = np.array([kps[g.queryIdx].pt for g in good], dtype=float)
        if scale < 1.0:  # pixel centres at integers: a resized pixel i spans (i + 0.5) / s
            ratio = np.array([gray.shape[1] / w, gray.shape[0] / h])
            live = (live + 0.5) / ratio - 0.5
        ref = self._ref_xy[[g.trainIdx for g in good]]
        return live, ref, len(good)

    def _homography(self, live_px: Arr, board_xy: Arr, n_matches: int) -> tuple[Arr, NDArray]:
        r = self.config.ransac
        flag = cv2.USAC_MAGSAC if r.estimator == "magsac" else cv2.RANSAC
        H, mask = cv2.findHomography(
            board_xy.astype(np.float64),
            live_px.astype(np.float64),
            flag,
            ransacReprojThreshold=r.reprojection_px,
            maxIters=r.max_iterations,
            confidence=r.confidence,
        )
        n_in = 0 if mask is None else int(mask.sum())
        if H is None or n_in < r.min_inliers:
            raise DetectionError(
                Reason.TOO_FEW_MATCHES,
                f"only {n_in} of {n_matches} matches agree on one homography "
                f"(at least {r.min_inliers} needed)",
            )
        return H, mask.ravel().astype(bool)

    def _coverage(self, board_xy: Arr) -> float:
        if len(board_xy) < 3:
            return 0.0
        hull = cv2.convexHull(board_xy.astype(np.float32)).reshape(-1, 2)
        sx, sy = self.config.reference.size_m
        return polygon_area(hull.astype(float)) / (sx * sy)

    @staticmethod
    def _homography_pose(H: Arr, K: Arr) -> Arr | None:
        """``cam_T_board`` from the homography alone (no depth, planar PnP by decomposition):
        a hint for a retry and a check on the depth plane."""
        try:
            M = np.linalg.solve(K, H)
        except np.linalg.LinAlgError:
            return None
        s = 2.0 / (np.linalg.norm(M[:, 0]) + np.linalg.norm(M[:, 1]))
        if M[2, 2] * s < 0:
            s = -s
        r1, r2 = M[:, 0] * s, M[:, 1] * s
        T = np.eye(4)
        T[:3, :3] = nearest_rotation(np.column_stack([r1, r2, np.cross(r1, r2)]))
        T[:3, 3] = M[:, 2] * s
        return T if np.all(np.isfinite(T)) else None

    # -- the learned method -------------------------------------------------------------
    @property
    def keypoint_network(self) -> KeypointNetwork:
        """The learned method's network, loaded on first use (the other methods never need
        its file)."""
        if self._network is None:
            self._network = KeypointNetwork(self.config.learned)
        return self._network

    def _learned(
        self,
        frame: RgbdFrame,
        ee_T_cam: Arr,
        model: CameraModel,
        pinholes: _Pinholes,
        t0: float,
    ) -> Detection:
        """Keypoints from the network, PnP on them, then (``learned.depth``) the refined
        method's depth plane with the keypoints' rays."""
        cfg = self.config.learned
        raw_px, _ = self.keypoint_network.find(frame.rgb)
        found = np.isfinite(raw_px[:, 0])
        board_all = np.array(list(cfg.keypoints.values()), dtype=float)
        n_found = int(found.sum())
        if n_found < cfg.min_keypoints:
            raise DetectionError(
                Reason.NO_BOARD,
                f"no board in view: the network finds {n_found} of the board's "
                f"{len(board_all)} keypoints (at least {cfg.min_keypoints} needed)",
            )
        raw_px, board_xy = raw_px[found], board_all[found]
        live_px = model.undistort_px(raw_px)
        cam_T_pnp, keep = self._pnp(live_px, board_xy, pinholes.K)
        raw_px, live_px, board_xy = raw_px[keep], live_px[keep], board_xy[keep]
        H = pinholes.K @ np.column_stack([cam_T_pnp[:3, 0], cam_T_pnp[:3, 1], cam_T_pnp[:3, 3]])
        H /= H[2, 2]
        w, h = frame.intrinsics.width, frame.intrinsics.height
        problem = homography_problem(H, self.config.reference.size_m, w, h)
        if problem is not None:
            raise DetectionError(Reason.DEGENERATE_HOMOGRAPHY, problem)
        rough = frame.base_T_ee @ ee_T_cam @ cam_T_pnp
        # ten keypoints' hull says little of how much is in view (two corners out of the
        # image halve it): the share of the print that the fitted pose puts in the image does
        coverage = print_in_view(H, self.config.reference.size_m, w, h)
        if coverage < self.config.ransac.min_coverage:
            raise DetectionError(
                Reason.PARTIAL_VIEW,
                f"{coverage:.0%} of the print is in the image by the {len(board_xy)} "
                f"keypoints' pose (at least {self.config.ransac.min_coverage:.0%} needed): "
                "the board is partly out of view",
                rough,
            )
        if cfg.depth:
            cam_T_board = self._refined(H, pinholes, frame.depth, live_px, board_xy, cam_T_pnp)
        else:
            cam_T_board = cam_T_pnp
        return Detection(
            base_T_board=frame.base_T_ee @ ee_T_cam @ cam_T_board,
            cam_T_board=cam_T_board,
            method="learned",
            n_matches=n_found,
            n_inliers=len(board_xy),
            coverage=coverage,
            time_s=time.perf_counter() - t0,
            homography=H,
            live_px=raw_px,
            board_xy=board_xy,
        )

    def _pnp(self, live_px: Arr, board_xy: Arr, K: Arr) -> tuple[Arr, NDArray[np.bool_]]:
        """``cam_T_board`` from keypoints on the top face (planar PnP: IPPE, then
        Levenberg-Marquardt), the worst keypoint dropped while it is farther than
        ``max_reprojection_px`` from the fit; and the kept keypoints' mask."""
        cfg = self.config.learned
        obj = np.column_stack([board_xy, np.zeros(len(board_xy))])
        keep = np.ones(len(obj), dtype=bool)
        while True:
            ok, rvec, tvec = cv2.solvePnP(
                obj[keep], live_px[keep], K, None, flags=cv2.SOLVEPNP_IPPE
            )
            if not ok:
                raise DetectionError(
                    Reason.DEGENERATE_HOMOGRAPHY, "PnP found no pose for the keypoints"
                )
            rvec, tvec = cv2.solvePnPRefineLM(obj[keep], live_px[keep], K, None, rvec, tvec)
            proj, _ = cv2.projectPoints(obj, rvec, tvec, K, None)
            err = np.linalg.norm(proj.reshape(-1, 2) - live_px, axis=1)
            worst = int(np.argmax(np.where(keep, err, -1.0)))
            if err[worst] <= cfg.max_reprojection_px:
                break
            if keep.sum() <= cfg.min_keypoints:
                raise DetectionError(
                    Reason.TOO_FEW_MATCHES,
                    f"the keypoints disagree on the board's pose: {int(keep.sum())} left, the "
                    f"worst {err[worst]:.0f} px off the fit (at most "
                    f"{cfg.max_reprojection_px:g} px)",
                )
            keep[worst] = False
        T = np.eye(4)
        T[:3, :3] = cv2.Rodrigues(rvec)[0]
        T[:3, 3] = tvec.ravel()
        return T, keep

    # -- the paper's method --------------------------------------------------------------
    def _paper(self, H: Arr, pinholes: _Pinholes, depth: NDArray[np.float32]) -> Arr:
        p = self.config.paper
        cx, cy = p.centre_m
        ax, ay = p.axis_m
        board = np.array([[cx, cy], [cx + ax, cy], [cx, cy + ay]])
        img = pinholes.to_depth(cv2.perspectiveTransform(board.reshape(-1, 1, 2), H).reshape(-1, 2))
        d = self.config.depth
        pts = []
        for name, (u, v) in zip(("centre", "+x", "+y"), img, strict=True):
            z, frac = window_depth(depth, u, v, d.window_px, d.min_range, d.max_range)
            if not np.isfinite(z) or frac < d.min_valid:
                raise DetectionError(
                    Reason.INVALID_DEPTH,
                    f"no valid depth at the print's {name} point (pixel {u:.0f}, {v:.0f}): "
                    f"{frac:.0%} of the window valid, at least {d.min_valid:.0%} needed",
                )
            pts.append(backproject(pinholes.K_depth, [[u, v]], [z])[0])
        pc, px, py = pts
        x_axis = (px - pc) * np.sign(ax)
        y_axis = (py - pc) * np.sign(ay)
        z_axis = np.cross(x_axis, y_axis)
        M = np.column_stack([v / np.linalg.norm(v) for v in (x_axis, y_axis, z_axis)])
        R = nearest_rotation(M)
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = pc - R @ np.array([cx, cy, 0.0])
        return T

    # -- the refined method --------------------------------------------------------------
    def _print_depth_points(self, H: Arr, pinholes: _Pinholes, depth: NDArray[np.float32]) -> Arr:
        """3-D points of valid depth pixels inside the print (shrunk by the margin)."""
        r, d = self.config.refined, self.config.depth
        quad = pinholes.to_depth(
            cv2.perspectiveTransform(
                print_corners(self.config.reference.size_m, r.margin_m).reshape(-1, 1, 2), H
            ).reshape(-1, 2)
        )
        h, w = depth.shape
        mask = np.zeros((h, w), np.uint8)
        cv2.fillConvexPoly(mask, np.round(quad).astype(np.int32), 1)
        mask &= valid_depth(depth, d.min_range, d.max_range).astype(np.uint8)
        v, u = np.nonzero(mask)
        if len(u) > r.max_depth_samples:
            step = len(u) / r.max_depth_samples
            idx = (np.arange(r.max_depth_samples) * step).astype(int)
            u, v = u[idx], v[idx]
        uv = np.column_stack([u, v]).astype(float)
        return backproject(pinholes.K_depth, uv, depth[v, u])

    def _inlier_depth_points(
        self, pinholes: _Pinholes, depth: NDArray[np.float32], live_px: Arr
    ) -> Arr:
        """3-D points of the inliers' own pixels, where their depth is valid."""
        d = self.config.depth
        h, w = depth.shape
        uv = np.round(pinholes.to_depth(live_px)).astype(int)
        uv = uv[(uv[:, 0] >= 0) & (uv[:, 0] < w) & (uv[:, 1] >= 0) & (uv[:, 1] < h)]
        z = depth[uv[:, 1], uv[:, 0]]
        ok = valid_depth(z, d.min_range, d.max_range)
        return backproject(pinholes.K_depth, uv[ok].astype(float), z[ok])

    def _refined(
        self,
        H: Arr,
        pinholes: _Pinholes,
        depth: NDArray[np.float32],
        live_px: Arr,
        board_xy: Arr,
        cam_T_rough: Arr | None,
    ) -> Arr:
        r = self.config.refined
        if r.plane_points == "print":
            pts = self._print_depth_points(H, pinholes, depth)
        else:
            pts = self._inlier_depth_points(pinholes, depth, live_px)
        if len(pts) < r.min_plane_points:
            raise DetectionError(
                Reason.INVALID_DEPTH,
                f"only {len(pts)} valid depth pixels on the print "
                f"(at least {r.min_plane_points} needed)",
            )
        z = float(np.median(pts[:, 2]))
        rng = np.random.default_rng(0)  # deterministic: same frame, same pose
        plane, on = fit_plane(pts, r.plane_threshold * z * z, r.plane_iterations, rng)
        if on.sum() < r.min_plane_points:
            raise DetectionError(
                Reason.INVALID_DEPTH,
                f"only {int(on.sum())} depth pixels lie on one plane "
                f"(at least {r.min_plane_points} needed)",
            )
        if cam_T_rough is not None:
            tilt = np.degrees(np.arccos(np.clip(plane.normal @ cam_T_rough[:3, 2], -1.0, 1.0)))
            if tilt > r.max_normal_gap_deg:
                raise DetectionError(
                    Reason.INVALID_DEPTH,
                    f"the depth plane's normal is {tilt:.1f} deg off the image's "
                    f"(at most {r.max_normal_gap_deg:g} deg): the depth does not show the print",
                )
        return self._in_plane_fit(plane, pinholes.K, live_px, board_xy)

    def _in_plane_fit(self, plane: Plane, K: Arr, live_px: Arr, board_xy: Arr) -> Arr:
        """Cut the inliers' rays with the plane; fit the print's points to the cuts in 2-D."""
        n = plane.normal
        # A basis of the plane: e1 along the camera's x projected on it, e2 = n × e1.
        e1 = np.array([1.0, 0.0, 0.0]) - n[0] * n
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(n, e1)
        E = np.column_stack([e1, e2, n])
        origin = -plane.offset * n  # the plane's point nearest to the camera
        cuts = plane.intersect(rays(K, live_px))
        q = (cuts - origin) @ E[:, :2]
        keep = np.ones(len(q), dtype=bool)
        for _ in range(3):
            R2, t2 = procrustes_2d(board_xy[keep], q[keep])
            res = np.linalg.norm(board_xy @ R2.T + t2 - q, axis=1)
            new = res < self.config.refined.point_threshold_m
            if new.sum() < self.config.ransac.min_inliers or np.array_equal(new, keep):
                break
            keep = new
        R = E @ np.block([[R2, np.zeros((2, 1))], [np.zeros((1, 2)), np.ones((1, 1))]])
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = origin + E[:, :2] @ t2
        return T
