"""Perception: Board Detector, hand-eye calibration, camera models. Pure numpy and OpenCV."""
