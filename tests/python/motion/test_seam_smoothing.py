"""umcvae.motion.seam_smoothing: the low-pass blended in around a sequence's seams only."""
import json
import os

import numpy as np
import pytest

from umcvae.evaluate import seam_metrics as sm
from umcvae.motion.seam_smoothing import SEAM_SMOOTHING, gaussian_kernel, seam_weights, smooth_seams

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
PARITY = os.path.join(ROOT, "tests", "fixtures", "parity")


def test_kernel_is_normalised_and_three_sigma_wide():
    k = gaussian_kernel(2.0)
    assert len(k) == 13 and k.sum() == pytest.approx(1.0) and k.argmax() == 6
    with pytest.raises(ValueError, match="sigma"):
        gaussian_kernel(0.0)


def test_weights_are_one_at_each_seam_and_zero_from_half_on():
    w = seam_weights([30, 30, 30], 90, 12)
    assert w[30] == 1.0 and w[60] == 1.0
    assert np.all(w[:19] == 0) and np.all(w[42:49] == 0) and np.all(w[72:] == 0)
    assert 0 < w[20] < w[25] < w[29] < 1 and w[31] == pytest.approx(w[29])
    # two seams 10 frames apart: the larger weight, not the sum
    close = seam_weights([20, 10, 20], 50, 12)
    assert close.max() == 1.0 and close[25] == pytest.approx(0.5 * (1 + np.cos(np.pi * 5 / 12)))
    assert not seam_weights([40], 40, 12).any()


def test_a_clip_and_a_straight_line_are_left_as_they_are():
    rng = np.random.default_rng(0)
    clip = rng.standard_normal((2, 50, 5)).astype(np.float32)
    assert np.array_equal(smooth_seams(clip, [50]), clip)
    line = np.repeat(np.linspace(0, 1, 90, dtype=np.float32)[None, :, None], 3, axis=2)
    np.testing.assert_allclose(smooth_seams(line, [45, 45]), line, atol=1e-6)  # the low-pass of a line is the line


def test_far_from_the_seams_nothing_changes_and_a_step_loses_its_jerk():
    rng = np.random.default_rng(1)
    motion = rng.standard_normal((1, 100, 4)).astype(np.float32) * 0.01
    motion[:, 50:] += 1.0  # a jump at the seam
    out = smooth_seams(motion, [50, 50])
    assert np.array_equal(out[:, :39], motion[:, :39]) and np.array_equal(out[:, 62:], motion[:, 62:])
    before, after = sm.jerk(motion[0][:, None, :3]), sm.jerk(out[0][:, None, :3])
    assert after.max() < 0.2 * before.max()


def test_the_frames_must_add_up():
    with pytest.raises(ValueError, match="do not match"):
        smooth_seams(np.zeros((1, 60, 3)), [30, 20])


def test_the_golden_is_this_function_of_the_decoded_motion():
    """sequence.smoothed.f32 (what Vitest checks web/motion/seamSmoothing.ts against) is the
    committed motion smoothed with the shipped settings."""
    with open(os.path.join(PARITY, "sequence.json")) as f:
        c = json.load(f)
    assert {k: c["seam_smoothing"][k] for k in SEAM_SMOOTHING} == SEAM_SMOOTHING
    load = lambda name: np.fromfile(os.path.join(PARITY, name), dtype="<f4").reshape(c["B"], c["T"], 147)
    motion, want = load(c["motion"]), load(c["smoothed"])
    assert np.abs(smooth_seams(motion, c["frames"]) - want).max() <= 1e-6
    assert np.abs(motion - want).max() > 1e-3
