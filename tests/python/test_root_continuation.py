"""umcvae.root_continuation: the root carried across the clock's blends."""
import numpy as np
import pytest

from umcvae.decoder_clock import plain_clock, restart_clock
from umcvae.root_continuation import blend_windows, continue_root
from umcvae.skeleton import TRANSLATION_SLICE

Z = TRANSLATION_SLICE.start + 2


def walk_that_restarts(frames=120, every=40, fade=12, speed=0.06, yaw_deg=0.0):
    """A root walking +Z at `speed` m/frame, facing yaw_deg, that the decoder sends back to the
    origin over each restart's blend (as it does)."""
    clock = restart_clock(plain_clock(frames), every, fade)
    m = np.zeros((1, frames, 147), np.float32)
    a = np.deg2rad(yaw_deg)
    m[..., 0:6] = [np.cos(a), 0, -np.sin(a), 0, 1, 0]  # first two columns of a yaw rotation
    local = clock[:, 0] * (1 - clock[:, 2]) + clock[:, 1] * clock[:, 2]  # the time the decoder follows
    m[0, :, Z] = speed * local
    m[0, :, TRANSLATION_SLICE.start + 1] = 0.02 * np.sin(local)  # height: left alone
    m[0, :, 6:144] = np.random.default_rng(0).standard_normal((frames, 138))  # joints: left alone
    return m, clock


def test_without_blends_nothing_changes():
    m, _ = walk_that_restarts()
    assert np.array_equal(continue_root(m, plain_clock(120)), m)
    assert np.array_equal(continue_root(m, None), m)


def test_a_walk_that_slides_back_at_each_restart_walks_on():
    m, clock = walk_that_restarts()
    assert blend_windows(clock) == [(40, 52), (80, 92)]
    assert np.diff(m[0, :, Z]).min() < -0.05  # decoded: back towards the origin
    out = continue_root(m, clock)
    step = np.diff(out[0, :, Z])
    assert step.min() > 0.03 and abs(out[0, -1, Z] - 0.06 * 119) < 0.2  # on at about the same speed
    assert step.max() <= 1.05 * np.abs(np.diff(m[0, :40, Z])).max()  # no step beyond the walk's own: no lurch
    np.testing.assert_array_equal(out[..., 6:144], m[..., 6:144])
    np.testing.assert_array_equal(out[..., TRANSLATION_SLICE.start + 1], m[..., TRANSLATION_SLICE.start + 1])


def test_a_heading_that_snaps_back_is_carried_on():
    m, clock = walk_that_restarts(yaw_deg=0.0)
    m[0, 52:, 0:6] = [1, 0, 0, 0, 1, 0]  # heading 0 after the first blend ...
    m[0, :40, 0:6] = [np.cos(np.pi / 3), 0, -np.sin(np.pi / 3), 0, 1, 0]  # ... 60 degrees before it
    out = continue_root(m, clock[:])
    f = np.cross(out[0, :, 0:3], out[0, :, 3:6])
    yaw = np.degrees(np.arctan2(f[:, 0], f[:, 2]))
    assert abs(yaw[30] - 60) < 1e-3 and abs(yaw[70] - 60) < 1.0


def test_a_clock_of_another_length_is_refused():
    m, clock = walk_that_restarts()
    with pytest.raises(ValueError, match="the clock has 60 frames"):
        continue_root(m, clock[:60])
