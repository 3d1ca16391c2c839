"""The learned Board Detector's network at inference: belief maps in, keypoint pixels out.

The network (rgc.learn.network, trained by ``rgc train-detector``) is run from its ONNX file
with OpenCV's DNN module, so inference needs nothing beyond the default install. The frame is
resized to the network's input with area averaging, as the training views were; each belief
map's peak, if high enough, is a keypoint, placed to a fraction of a cell by the weighted
centroid of the map around the peak.

Pixel conventions: pixel centres at integers, so a point at ``u`` in an image scaled by ``s``
is at ``(u + 0.5) * s - 0.5``.
"""

from __future__ import annotations

import cv2
import numpy as np
from numpy.typing import NDArray

from configs.errors import AssetError
from perception.detector_config import LearnedConfig

Arr = NDArray[np.float64]
#: the belief maps are at half the network's input resolution (rgc.learn.network)
MAP_STRIDE = 2
#: half size of the window around a peak whose centroid places the keypoint, cells
CENTROID_HALF = 2


def to_input(rgb: NDArray[np.uint8], size: tuple[int, int]) -> NDArray[np.uint8]:
    """The frame resized to the network's input (width, height), area-averaged."""
    if (rgb.shape[1], rgb.shape[0]) == tuple(size):
        return rgb
    return cv2.resize(rgb, tuple(size), interpolation=cv2.INTER_AREA)


def scale_px(uv: Arr, factor: float | Arr) -> Arr:
    """Pixels ``uv`` (N, 2) of an image, in the same image scaled by ``factor`` (one, or one
    per axis: u, v)."""
    return (np.asarray(uv, dtype=float) + 0.5) * factor - 0.5


def peaks(belief: NDArray[np.float32], min_belief: float) -> tuple[Arr, Arr]:
    """Each map's keypoint, in map cells (K, 2) (NaN where its peak is below ``min_belief``),
    and each map's peak value (K,)."""
    k, h, w = belief.shape
    out = np.full((k, 2), np.nan)
    top = belief.reshape(k, -1).max(axis=1).astype(float)
    for i in range(k):
        if top[i] < min_belief:
            continue
        v, u = np.unravel_index(int(np.argmax(belief[i])), (h, w))
        v0, v1 = max(v - CENTROID_HALF, 0), min(v + CENTROID_HALF + 1, h)
        u0, u1 = max(u - CENTROID_HALF, 0), min(u + CENTROID_HALF + 1, w)
        # the centroid of the map's part above half its peak: the peak's own blob only
        win = np.clip(belief[i, v0:v1, u0:u1].astype(float) - 0.5 * top[i], 0.0, None)
        vv, uu = np.mgrid[v0:v1, u0:u1]
        out[i] = (win * uu).sum() / win.sum(), (win * vv).sum() / win.sum()
    return out, top


class KeypointNetwork:
    """The trained network of ``config.model``.

    Raises:
        AssetError: the model file is missing or unreadable, or its output does not have one
            belief map per configured keypoint.
    """

    def __init__(self, config: LearnedConfig) -> None:
        self.config = config
        path = config.model_path
        if not path.is_file():
            raise AssetError(
                f"no learned detector model at {path}: train one with `rgc train-detector`"
            )
        try:
            self._net = cv2.dnn.readNetFromONNX(str(path))
        except cv2.error as exc:
            raise AssetError(f"cannot read the learned detector model {path}: {exc}") from exc
        w, h = config.input_size
        maps = self.belief(np.zeros((h, w, 3), np.uint8))
        want = (len(config.keypoints), h // MAP_STRIDE, w // MAP_STRIDE)
        if maps.shape != want:
            raise AssetError(
                f"{path}: the network gives belief maps of shape {maps.shape}, "
                f"the config needs {want} (keypoints, height, width)"
            )

    def belief(self, rgb: NDArray[np.uint8]) -> NDArray[np.float32]:
        """The belief maps (K, h, w) of a frame of any size."""
        img = to_input(rgb, self.config.input_size)
        blob = cv2.dnn.blobFromImage(img, scalefactor=1.0 / 255.0, swapRB=False)
        self._net.setInput(blob)
        return np.asarray(self._net.forward()[0], dtype=np.float32)

    def find(self, rgb: NDArray[np.uint8]) -> tuple[Arr, Arr]:
        """Each keypoint's pixel in ``rgb`` (K, 2), NaN where it was not found, and its
        belief (K,)."""
        cells, top = peaks(self.belief(rgb), self.config.min_belief)
        in_px = scale_px(cells, MAP_STRIDE)
        w, h = self.config.input_size
        return scale_px(in_px, np.array([rgb.shape[1] / w, rgb.shape[0] / h])), top
