"""The motion unit: from the decoder's output to the motion the page draws and downloads.

`run(decoded, request, steps, joints_fn)` applies the steps in the order the manifest's
`motion_steps` lists them, each with its settings; every step is one module of this package with a
twin of the same name in web/motion/ (the page's `run`, web/motion/run.ts). Evaluation, samples,
the figures and the parity goldens call this `run`, so they see the motion the page shows and
downloads. The viewer's grounding (web/viewer/motionClip.ts `groundShift`) is not a step: it places
the drawn body, of the visitor's chosen shape, on the floor and is not part of the motion.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from umcvae.motion import foot_lock, seam_smoothing


@dataclass(frozen=True)
class MotionRequest:
    """What the steps need of the request: a sequence's segment lengths (None: a clip), whether the
    foot lock is on (the page's toggle) and the frame rate."""
    segments: tuple[int, ...] | None = None
    foot_lock: bool = True
    fps: float = 20.0


STEPS = {"seam_smoothing": seam_smoothing.step, "foot_lock": foot_lock.step}

# What the export writes as the manifest's motion_steps, in the order they run: each step's name,
# settings and the manifest's words for it ("detail", which the steps ignore).
MOTION_STEPS = ({"name": "seam_smoothing", **seam_smoothing.SEAM_SMOOTHING, "detail": seam_smoothing.DETAIL},
                {"name": "foot_lock", **foot_lock.FOOT_LOCK, "detail": foot_lock.DETAIL})


def step_settings(steps, name: str) -> dict | None:
    """The settings of the step called `name` in a manifest's motion_steps, or None."""
    return next((s for s in steps if s["name"] == name), None)


def run(decoded: np.ndarray, request: MotionRequest, steps, joints_fn) -> tuple[np.ndarray, np.ndarray]:
    """decoded [N, T, 147] -> (motion [N, T, 147], its joints [N, T, 24, 3]) after every step of
    `steps` (dicts with a "name" and the step's settings), in their order; joints_fn: poses ->
    joints on the body's rest skeleton (umcvae.motion_joints.JointsFromPoses), or None where no step
    needs joints (then the joints returned are None)."""
    motion, joints = np.asarray(decoded, dtype=np.float32), None
    for settings in steps:
        name = settings.get("name")
        if name not in STEPS:
            raise ValueError(f"unknown motion step {name!r}; known: {sorted(STEPS)}")
        motion, joints = STEPS[name](motion, joints, request, settings, joints_fn)
    if joints is None and joints_fn is not None:
        joints = joints_fn(motion)
    return motion, joints
