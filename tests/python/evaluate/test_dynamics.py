"""umcvae.evaluate.dynamics: alternating steps, foot skating, per-action dynamics and ratios."""
import numpy as np
import pytest

from umcvae.evaluate.dynamics import (alternating_steps, ankle_separation, dynamics, ratios_to_real, skating_ratio,
                                     wrist_swings)
from umcvae.skeleton import SMPL_JOINTS

J = {n: i for i, n in enumerate(SMPL_JOINTS)}


def body(frames: int, n: int = 1) -> np.ndarray:
    """A standing body facing +Z: hips 10 cm either side, ankles under them, feet on the floor."""
    joints = np.zeros((n, frames, 24, 3))
    joints[..., 1] = 0.9
    joints[:, :, J["left_hip"], 0], joints[:, :, J["right_hip"], 0] = 0.1, -0.1
    for side, x in (("left", 0.1), ("right", -0.1)):
        joints[:, :, J[f"{side}_ankle"]] = [x, 0.08, 0.0]
        joints[:, :, J[f"{side}_foot"]] = [x, 0.02, 0.1]
    return joints


def walking(frames=61, steps_per_s=2.0, amplitude=0.3, fps=20.0):
    j = body(frames)
    phase = np.pi * steps_per_s * np.arange(frames) / fps  # one step = half a stride cycle
    sep = amplitude * np.sin(phase)  # left ankle minus right ankle, along +Z
    j[0, :, J["left_ankle"], 2] += sep / 2
    j[0, :, J["right_ankle"], 2] -= sep / 2
    return j


def test_ankle_separation_is_along_the_heading():
    j = walking()
    assert ankle_separation(j)[0].max() == pytest.approx(0.3, abs=0.01)
    turned = j[..., [2, 1, 0]] * [1, 1, -1]  # the same walk, facing +X: a rotation about Y
    assert ankle_separation(turned)[0] == pytest.approx(ankle_separation(j)[0], abs=1e-9)


def test_alternating_steps_counts_steps_and_ignores_jitter_inside_the_dead_band():
    assert alternating_steps(walking(steps_per_s=2.0))[0] == pytest.approx(2.0, abs=0.35)
    assert alternating_steps(walking(steps_per_s=1.0))[0] == pytest.approx(1.0, abs=0.35)
    assert alternating_steps(walking(amplitude=0.04))[0] == 0.0  # ankles never more than 4 cm apart
    assert alternating_steps(body(60))[0] == 0.0


def waving(hz: float, amplitude: float, frames: int = 64, fps: float = 20.0, wrist: str = "right_wrist"):
    j = body(frames)
    j[0, :, J[wrist], 0] += amplitude * np.sin(2 * np.pi * hz * np.arange(frames) / fps)
    return j


def test_wrist_swings_count_a_wave_and_not_a_sway():
    duration = 63 / 20.0
    assert wrist_swings(waving(2.0, 0.15))[0] == pytest.approx(2 * 2.0, abs=1.5 / duration)  # two reversals a cycle
    assert wrist_swings(waving(1.0, 0.15, wrist="left_wrist"))[0] == pytest.approx(2 * 1.0, abs=1.5 / duration)
    assert wrist_swings(waving(0.5, 0.10))[0] == 0.0  # a slow sway of the raised hand
    assert wrist_swings(waving(2.0, 0.01))[0] == 0.0  # jitter inside the dead band
    turned = waving(2.0, 0.15)[..., [2, 1, 0]]  # the same wave along another axis
    assert wrist_swings(turned)[0] == wrist_swings(waving(2.0, 0.15))[0]
    assert wrist_swings(body(64))[0] == 0.0


def test_skating_ratio_flags_a_foot_that_slides_on_the_floor_only():
    fps, frames = 20.0, 40
    still = body(frames)
    assert skating_ratio(still)[0] == 0.0
    slide = body(frames)
    slide[0, :, J["left_foot"], 2] += np.arange(frames) * 1.0 / fps  # 1 m/s along the floor
    assert skating_ratio(slide)[0] > 0.8
    lifted = slide.copy()
    lifted[0, :, J["left_foot"], 1] = 0.2  # the same motion 20 cm above the floor: a swing, no skate
    assert skating_ratio(lifted)[0] == 0.0
    slow = body(frames)
    slow[0, :, J["left_foot"], 2] += np.arange(frames) * 0.3 / fps  # 0.3 m/s: under the threshold
    assert skating_ratio(slow)[0] == 0.0
    # heights above the clip's lowest joint (HumanML3D's floor): sunk or floating, the same slide
    for dy in (-0.03, 0.04):
        moved = slide.copy()
        moved[..., 1] += dy
        assert skating_ratio(moved)[0] == skating_ratio(slide)[0]
    # a foot 4 cm above the other (planted) one skates; 6 cm above it swings
    for dy, skates in ((0.04, True), (0.06, False)):
        raised = slide.copy()
        raised[0, :, J["left_foot"], 1] = raised[0, :, J["right_foot"], 1] + dy
        assert bool(skating_ratio(raised)[0] > 0.8) == skates


def test_dynamics_per_action_and_ratios_to_real():
    names = ["walk", "wave-right-hand"]
    walk, stand = walking(), body(61)
    stand[0, :, J["right_wrist"], 0] += 0.1 * np.sin(np.arange(61))  # a waving wrist
    joints = np.concatenate([walk, stand])
    real = dynamics(joints, np.array([0, 1]), names)
    assert set(real) == {"walk", "wave-right-hand", "all"}
    assert "steps_per_s" in real["walk"] and "steps_per_s" not in real["wave-right-hand"]
    assert "swings_per_s" in real["wave-right-hand"] and "swings_per_s" not in real["walk"]
    glide = np.concatenate([body(61), body(61)])
    fake = dynamics(glide, np.array([0, 1]), names)
    r = ratios_to_real(fake, real)
    assert r["walk"]["ankles"] == pytest.approx(0.0) and r["walk"]["steps_per_s"] == pytest.approx(0.0)
    assert r["wave-right-hand"]["wrists"] == pytest.approx(0.0) and r["wave-right-hand"]["swings_per_s"] == 0.0
    assert ratios_to_real(real, real)["walk"] == pytest.approx({"ankles": 1.0, "steps_per_s": 1.0})
    with pytest.raises(ValueError, match="joints"):
        dynamics(np.zeros((2, 5, 23, 3)), np.array([0, 1]), names)
