"""Parameters of the Board Detector (configs/detector.yaml), validated on load."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from configs import config_path
from configs.schema import bounds, load
from control.pose import Pose

POS = bounds(lo=0.0, open_lo=True)
Method = Literal["paper", "refined", "learned"]


@dataclass(frozen=True)
class ReferenceConfig:
    """The user's reference image of the board's top face (the paper's TaskBoard.png).

    Attributes:
        image: file name under configs/ (or a path); it maps exactly onto the top face.
        size_m: printed area, m: x (image width, board +x), y (image height, board -y).
        scale: the reference is resized by this factor before SIFT (close to the size the
            print has in the live view: fewer, better-matching features, faster matching).
    """

    image: str = "taskboard.png"
    size_m: tuple[float, float] = field(default=(0.32, 0.22), metadata=POS)
    scale: float = field(default=1.0, metadata=bounds(lo=0.05, hi=1.0))


@dataclass(frozen=True)
class SiftConfig:
    """cv2.SIFT_create parameters (0 features = no limit), and ``live_scale``: the live image
    is resized by this factor before SIFT (its keypoints are mapped back to the full image's
    pixels; SIFT's cost goes with the pixels it sees)."""

    live_scale: float = field(default=1.0, metadata=bounds(lo=0.1, hi=1.0))
    features: int = field(default=0, metadata=bounds(lo=0))
    octave_layers: int = field(default=3, metadata=bounds(lo=1))
    contrast_threshold: float = field(default=0.04, metadata=POS)
    edge_threshold: float = field(default=10.0, metadata=POS)
    sigma: float = field(default=1.6, metadata=POS)


@dataclass(frozen=True)
class MatchConfig:
    """FLANN k-d tree matching and Lowe's ratio test."""

    trees: int = field(default=5, metadata=bounds(lo=1))
    checks: int = field(default=50, metadata=bounds(lo=1))
    ratio: float = field(default=0.75, metadata=bounds(lo=0.0, hi=1.0, open_lo=True))
    min_matches: int = field(default=25, metadata=bounds(lo=4))


@dataclass(frozen=True)
class RansacConfig:
    """The homography's robust fit (cv2.findHomography)."""

    estimator: Literal["ransac", "magsac"] = "ransac"
    reprojection_px: float = field(default=3.0, metadata=POS)
    confidence: float = field(default=0.999, metadata=bounds(lo=0.5, hi=1.0, open_lo=True))
    max_iterations: int = field(default=5000, metadata=bounds(lo=10))
    min_inliers: int = field(default=20, metadata=bounds(lo=4))
    min_coverage: float = field(default=0.6, metadata=bounds(lo=0.0, hi=1.0))


@dataclass(frozen=True)
class DepthConfig:
    """How depth pixels are read (0 marks an invalid pixel).

    Attributes:
        window_px: half size of the square window around a point; its valid pixels' median is
            the point's depth (the paper's three points).
        min_valid: fraction of a window's pixels that must be valid.
        min_range, max_range: depths outside are treated as invalid, m.
    """

    window_px: int = field(default=6, metadata=bounds(lo=0))
    min_valid: float = field(default=0.3, metadata=bounds(lo=0.0, hi=1.0, open_lo=True))
    min_range: float = field(default=0.1, metadata=bounds(lo=0.0))
    max_range: float = field(default=3.0, metadata=POS)


@dataclass(frozen=True)
class PaperConfig:
    """The paper's three reference points: a centre and points along board +x and +y.

    Attributes:
        centre_m: the centre point on the print, board frame, m.
        axis_m: offsets of the x point along board x and of the y point along board y, m
            (a negative offset takes the point on the negative axis).
    """

    centre_m: tuple[float, float] = (0.0, 0.0)
    axis_m: tuple[float, float] = (0.1, 0.07)

    def __post_init__(self) -> None:
        if min(abs(self.axis_m[0]), abs(self.axis_m[1])) < 1e-3:
            raise ValueError("axis_m: offsets must be at least 1 mm from the centre")


@dataclass(frozen=True)
class RefinedConfig:
    """The refined method: a robust plane through the print, rays of all inliers onto it.

    Attributes:
        plane_points: ``print``: the plane is fitted to (a grid of) all valid depth pixels
            inside the print; ``inliers``: to the depth at the homography inliers only
            (fewer points, a noisier plane; kept for comparison).
        margin_m: depth pixels are taken inside the print shrunk by this margin, m.
        max_depth_samples: at most this many depth pixels (an even grid) for the plane.
        plane_iterations: RANSAC hypotheses of the plane.
        plane_threshold: base inlier distance from the plane, m, at 1 m depth; scaled by
            depth squared like the sensor's noise.
        point_threshold_m: inliers whose ray meets the plane farther than this from where
            the board pose puts them are dropped (features on parts standing on the print).
        min_plane_points: the plane needs at least this many valid depth pixels.
        max_normal_gap_deg: the depth plane's normal may differ at most this much from the
            normal that the homography alone implies (else the depth shows something else).
    """

    plane_points: Literal["print", "inliers"] = "print"
    margin_m: float = field(default=0.01, metadata=bounds(lo=0.0))
    max_depth_samples: int = field(default=6000, metadata=bounds(lo=100))
    plane_iterations: int = field(default=100, metadata=bounds(lo=1))
    plane_threshold: float = field(default=0.007, metadata=POS)
    point_threshold_m: float = field(default=0.002, metadata=POS)
    min_plane_points: int = field(default=200, metadata=bounds(lo=3))
    max_normal_gap_deg: float = field(default=10.0, metadata=bounds(lo=0.0, hi=90.0))


@dataclass(frozen=True)
class LearnedConfig:
    """The learned method: a keypoint network's belief maps, then PnP (DOPE-style).

    Attributes:
        model: the ONNX network under configs/ (or a path), made by ``rgc train-detector``;
            its training record is the JSON file beside it (same name, ``.json``).
        keypoints: name -> board x, y on the top face (z = 0), m, in the network's channel
            order: the print's corners and the board's features it is trained to find.
        input_size: width, height the frame is resized to before the network, px.
        min_belief: a belief map whose peak is lower holds no keypoint.
        min_keypoints: fewer found keypoints: the detection fails ("no board").
        depth: refine with the depth image (the refined method's plane through the print,
            the keypoints' rays cut with it); ``false``: PnP on the colour image alone.
        max_reprojection_px: keypoints farther than this from the PnP fit are dropped.
    """

    model: str = "board_keypoints.onnx"
    keypoints: dict[str, tuple[float, float]] = field(default_factory=dict)
    input_size: tuple[int, int] = field(default=(160, 120), metadata=bounds(lo=16))
    min_belief: float = field(default=0.3, metadata=bounds(lo=0.0, hi=1.0, open_lo=True))
    min_keypoints: int = field(default=6, metadata=bounds(lo=4))
    depth: bool = True
    max_reprojection_px: float = field(default=12.0, metadata=POS)

    def __post_init__(self) -> None:
        if self.keypoints and len(self.keypoints) < self.min_keypoints:
            raise ValueError(
                f"keypoints: {len(self.keypoints)} given, fewer than min_keypoints "
                f"({self.min_keypoints})"
            )

    @property
    def model_path(self) -> Path:
        """The network: a file under configs/ unless the key holds a path."""
        p = Path(self.model)
        return p if p.is_absolute() or len(p.parts) > 1 else config_path(self.model)


@dataclass(frozen=True)
class DetectorConfig:
    """configs/detector.yaml.

    Attributes:
        overhead: the hand pose ``base_T_ee`` from which the board is first viewed.
    """

    overhead: Pose
    method: Method = "refined"
    reference: ReferenceConfig = field(default_factory=ReferenceConfig)
    sift: SiftConfig = field(default_factory=SiftConfig)
    match: MatchConfig = field(default_factory=MatchConfig)
    ransac: RansacConfig = field(default_factory=RansacConfig)
    depth: DepthConfig = field(default_factory=DepthConfig)
    paper: PaperConfig = field(default_factory=PaperConfig)
    refined: RefinedConfig = field(default_factory=RefinedConfig)
    learned: LearnedConfig = field(default_factory=LearnedConfig)

    @property
    def reference_path(self) -> Path:
        """The reference image: a file under configs/ unless the key holds a path."""
        p = Path(self.reference.image)
        return p if p.is_absolute() or len(p.parts) > 1 else config_path(self.reference.image)


def load_detector_config(path: str | Path | None = None) -> DetectorConfig:
    """Load and validate configs/detector.yaml (or ``path``)."""
    return load(DetectorConfig, path or config_path("detector.yaml"))
