"""umcvae.motion.run: the manifest's steps applied in their order; its end-to-end golden (Vitest
checks web/motion/run.ts against the same files)."""
import json
import os

import numpy as np
import pytest

from umcvae.motion import MOTION_STEPS, MotionRequest, run, step_settings
from umcvae.motion.foot_lock import lock_feet
from umcvae.motion.seam_smoothing import smooth_seams

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
PARITY = os.path.join(ROOT, "tests", "fixtures", "parity")
BODY = os.path.join(ROOT, "public", "models", "body.glb")


def joints_fn():
    from umcvae.motion_joints import JointsFromPoses
    return JointsFromPoses(BODY)


def test_the_steps_the_export_writes_are_the_manifests():
    with open(os.path.join(ROOT, "public", "models", "manifest.json")) as f:
        steps = json.load(f)["motion_steps"]
    assert steps == [dict(s) for s in MOTION_STEPS]
    assert [s["name"] for s in steps] == ["seam_smoothing", "foot_lock"]


def test_no_steps_and_unknown_steps():
    motion = np.random.default_rng(0).standard_normal((1, 20, 147)).astype(np.float32)
    out, joints = run(motion, MotionRequest(), [], None)
    assert np.array_equal(out, motion) and joints is None
    with pytest.raises(ValueError, match="unknown motion step 'spin'"):
        run(motion, MotionRequest(), [{"name": "spin"}], None)


def test_run_is_its_steps_in_order_and_the_lock_follows_the_toggle():
    with open(os.path.join(PARITY, "sequence.json")) as f:
        c = json.load(f)
    motion = np.fromfile(os.path.join(PARITY, c["motion"]), dtype="<f4").reshape(c["B"], c["T"], 147)
    fk = joints_fn()
    request = MotionRequest(segments=tuple(c["frames"]))
    got, joints = run(motion, request, MOTION_STEPS, fk)
    smoothed = smooth_seams(motion, c["frames"])
    want, want_joints = lock_feet(smoothed, fk(smoothed))
    assert np.abs(got - want).max() <= 1e-6 and np.abs(joints - want_joints).max() <= 1e-5
    unlocked, _ = run(motion, MotionRequest(segments=tuple(c["frames"]), foot_lock=False), MOTION_STEPS, fk)
    assert np.abs(unlocked - smoothed).max() <= 1e-6
    clip, _ = run(motion, MotionRequest(foot_lock=False), MOTION_STEPS, fk)  # a clip: no seams
    assert np.array_equal(clip, motion)
    assert step_settings(MOTION_STEPS, "foot_lock")["height_m"] == 0.05 and step_settings(MOTION_STEPS, "x") is None


def test_the_end_to_end_golden_is_what_run_gives_now():
    """motion_run.json: a clip case and the sequence through every step of the manifest."""
    with open(os.path.join(PARITY, "motion_run.json")) as f:
        c = json.load(f)
    assert c["motion_steps"] == [dict(s) for s in MOTION_STEPS]
    fk = joints_fn()
    for key in ("clip", "sequence"):
        e = c[key]
        load = lambda name: np.fromfile(os.path.join(PARITY, name), dtype="<f4").reshape(e["B"], e["T"], 147)  # noqa: E731
        segments = None if e["segments"] is None else tuple(e["segments"])
        motion = load(e["motion"])
        got, _ = run(motion, MotionRequest(segments=segments, fps=c["fps"]), c["motion_steps"], fk)
        assert np.abs(got - load(e["out"])).max() <= 1e-6, key
        assert np.abs(got - motion).max() > 1e-3, key  # the steps did act
