"""umcvae.evaluate.hand_speed: the wrists' speed relative to the pelvis, and its table."""
import numpy as np
import pytest

from umcvae.evaluate.hand_speed import WRISTS, markdown, wrist_speed


def test_wrist_speed_is_relative_to_the_pelvis_in_cm_per_frame():
    t = np.arange(11, dtype=np.float64)
    joints = np.zeros((2, 11, 24, 3))
    joints[:, :, :, 2] = 0.05 * t[None, :, None]  # the whole body walks 5 cm a frame: no hand motion
    joints[1, :, WRISTS[0], 0] += 0.02 * t  # sample 1: the left wrist also moves 2 cm a frame sideways
    speed = wrist_speed(joints)
    assert speed[0] == pytest.approx(0.0, abs=1e-9)
    assert speed[1] == pytest.approx(1.0)  # (2 + 0) / 2 wrists
    wave = np.zeros((1, 40, 24, 3))
    wave[0, :, WRISTS[1], 0] = 0.1 * np.sin(np.arange(40) * 2.0)  # a fast oscillation
    assert wrist_speed(wave)[0] > 2 * wrist_speed(0.1 * wave)[0] > 0
    with pytest.raises(ValueError, match="joints"):
        wrist_speed(np.zeros((2, 1, 24, 3)))


def test_markdown_reports_the_ratio_to_real():
    table = markdown([{"action": "wave", "windows": 3, "real": 2.0, "recon": 0.6, "prior": 0.5}])
    assert "| wave | 2.00 | 0.60 | 0.50 | 0.25 |" in table
