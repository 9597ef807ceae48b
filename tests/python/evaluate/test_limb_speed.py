"""umcvae.evaluate.limb_speed: limb speed relative to the pelvis, and its table."""
import numpy as np
import pytest

from umcvae.evaluate.limb_speed import LIMBS, limb_speed, markdown
from umcvae.skeleton import SMPL_JOINTS

LEFT_WRIST, RIGHT_ANKLE = SMPL_JOINTS.index("left_wrist"), SMPL_JOINTS.index("right_ankle")


def test_limb_speed_is_relative_to_the_pelvis_in_cm_per_frame():
    t = np.arange(11, dtype=np.float64)
    joints = np.zeros((2, 11, 24, 3))
    joints[:, :, :, 2] = 0.05 * t[None, :, None]  # the whole body glides 5 cm a frame: no limb motion
    joints[1, :, LEFT_WRIST, 0] += 0.02 * t  # sample 1: the left wrist also moves 2 cm a frame sideways
    speed = limb_speed(joints)
    assert speed[0] == pytest.approx(0.0, abs=1e-9)
    assert speed[1] == pytest.approx(1.0)  # (2 + 0) / 2 wrists
    assert limb_speed(joints, LIMBS["ankles"])[1] == pytest.approx(0.0, abs=1e-9)
    step = np.zeros((1, 40, 24, 3))
    step[0, :, RIGHT_ANKLE, 2] = 0.3 * np.sin(np.arange(40) * 0.3)  # a stepping foot
    assert limb_speed(step, LIMBS["ankles"])[0] > 2 * limb_speed(0.1 * step, LIMBS["ankles"])[0] > 0
    with pytest.raises(ValueError, match="joints"):
        limb_speed(np.zeros((2, 1, 24, 3)))


def test_markdown_has_a_column_per_limb_and_path():
    row = {"action": "walk", "windows": 3, "wrists": {"real": 5.5, "recon": 0.6, "prior": 0.9},
           "ankles": {"real": 6.5, "recon": 0.47, "prior": 0.61}}
    table = markdown([row])
    assert "wrists: real | wrists: recon | wrists: prior | ankles: real" in table
    assert "| walk | 5.50 | 0.60 | 0.90 | 6.50 | 0.47 | 0.61 |" in table
