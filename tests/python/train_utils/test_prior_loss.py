"""train_utils.prior_loss: blind to the phase, not to the motion; wired into compute_losses."""
import math

import pytest
import torch

from umcvae.train_utils.config import TrainConfig
from umcvae.train_utils.losses import compute_losses
from umcvae.train_utils.prior_loss import shift_invariant_loss


def wave(frames=64, phase=0.0, amplitude=1.0, offset=0.0, channels=5):
    t = torch.arange(frames, dtype=torch.float32)[None, :, None]
    return offset + amplitude * torch.sin(2 * math.pi * 4 * t / frames + phase).expand(1, frames, channels)


def test_a_circular_shift_costs_nothing_where_pose_l2_is_large():
    target = wave()
    shifted = torch.roll(target, 5, dims=1)
    assert shift_invariant_loss(shifted, target).item() < 1e-10
    assert torch.mean((shifted - target) ** 2).item() > 0.5


def test_the_phase_average_is_penalised():
    """The L2 optimum for an unknown phase (no oscillation) is what this loss rejects."""
    target = wave(phase=0.3, offset=0.5)
    flat = torch.full_like(target, 0.5)
    assert shift_invariant_loss(flat, target).item() > 0.2
    assert shift_invariant_loss(wave(phase=2.0, offset=0.5), target).item() < 0.02  # another phase: fine
    assert shift_invariant_loss(wave(amplitude=0.5, offset=0.5), target).item() > 0.05  # too small a wave
    # a constant offset is compared exactly: bin 0 of rfft / sqrt(T) is mean * sqrt(T), over 33 bins
    assert shift_invariant_loss(wave(offset=0.9, phase=0.3), target).item() == pytest.approx(0.16 * 64 / 33, rel=1e-3)


def test_shapes_are_checked():
    with pytest.raises(ValueError, match=r"\[B, T, C\]"):
        shift_invariant_loss(torch.zeros(2, 8, 3), torch.zeros(2, 9, 3))


def test_compute_losses_uses_it_only_on_prior_rows():
    motion = torch.cat([wave(), wave(phase=1.0)])
    recon = torch.cat([wave(), torch.roll(wave(phase=1.0), 7, dims=1)])  # row 1: right up to its phase
    out = {"recon": recon, "mu": torch.zeros(2, 4), "logvar": torch.zeros(2, 4)}
    l2 = compute_losses({**out, "from_prior": torch.tensor([False, True])}, motion, TrainConfig(body=None))
    spec = compute_losses({**out, "from_prior": torch.tensor([False, True])}, motion,
                          TrainConfig(body=None, prior_loss="spectrum"))
    assert l2["pose"].item() > 0.1 and "prior_spectrum" not in l2
    assert spec["pose"].item() < 1e-10 and spec["prior_spectrum"].item() < 1e-10
    wrong = compute_losses({**out, "from_prior": torch.tensor([True, False])}, motion,
                           TrainConfig(body=None, prior_loss="spectrum"))
    assert wrong["pose"].item() > 0.1  # row 1 is now under pose L2, which sees the shift
    with pytest.raises(ValueError, match="prior_loss"):
        TrainConfig(prior_loss="fft")


def test_a_long_decode_is_scored_window_by_window_against_its_clips_frames():
    """train.prior_decode_frames: each 64 frames of a long decode get the phase-blind loss against the
    clip's own; a window wholly past the clip's end is in no loss and in no mean."""
    from umcvae.train_utils.losses import continued_spectrum
    target = torch.cat([wave(), wave(amplitude=0.2)], dim=1)  # the clip slows after frame 64
    kept_on = torch.cat([torch.roll(wave(), 3, dims=1), torch.roll(wave(amplitude=0.2), 9, dims=1)], dim=1)
    same_swing = torch.cat([wave(), wave()], dim=1)  # the first window's swing carried on
    assert continued_spectrum(kept_on, target, None, 64).item() < 1e-10
    assert continued_spectrum(same_swing, target, None, 64).item() > 0.05
    ended = torch.ones(1, 128, dtype=torch.bool)
    ended[:, 64:] = False  # the clip ends at frame 64: its second window is padding
    alone = continued_spectrum(same_swing[:, :64], target[:, :64], None, 64)
    assert torch.allclose(continued_spectrum(same_swing, target, ended, 64), alone)
    half = ended.clone()
    half[:, 64:96] = True
    assert continued_spectrum(same_swing, target, half, 64).item() > 0.0


def test_windows_across_the_64th_frame_see_a_jump_there_that_back_to_back_windows_do_not():
    """train.prior_score_stride: a decode that starts its swing afresh at frame 64 (each 64 frames a
    phase-shifted copy of the clip's own) costs nothing to back-to-back windows, and the window over
    frames 32-96 (stride 32) sees the jump."""
    from umcvae.train_utils.losses import continued_spectrum
    target = wave(128)
    restarted = torch.cat([torch.roll(target[:, :64], 20, dims=1), torch.roll(target[:, 64:], 41, dims=1)], dim=1)
    assert continued_spectrum(restarted, target, None, 64).item() < 1e-10
    assert continued_spectrum(restarted, target, None, 64, 32).item() > 1e-3
    assert continued_spectrum(target, target, None, 64, 32).item() < 1e-10
    # the same jump in the frame-to-frame change: train.prior_velocity
    pose_only = continued_spectrum(restarted, target, None, 64, 32).item()
    assert continued_spectrum(restarted, target, None, 64, 32, velocity=4.0).item() - pose_only > 0.05
    assert continued_spectrum(restarted, target, None, 64, 0, velocity=4.0).item() < 1e-3  # back to back: unseen (63 changes: leakage only)
    assert continued_spectrum(target, target, None, 64, 32, velocity=4.0).item() < 1e-10


def test_compute_losses_scores_the_long_decodes_of_the_prior_rows():
    motion = torch.cat([wave(128), wave(128, phase=1.0)])
    recon = motion[:, :64].clone()
    long = torch.roll(motion[1:], 5, dims=1)
    out = {"recon": recon, "mu": torch.zeros(2, 4), "logvar": torch.zeros(2, 4),
           "from_prior": torch.tensor([False, True]), "prior_recon": long}
    tc = TrainConfig(body=None, prior_loss="spectrum")
    assert compute_losses(out, motion, tc)["prior_spectrum"].item() < 1e-6
    flat = compute_losses({**out, "prior_recon": torch.zeros_like(long)}, motion, tc)
    assert flat["prior_spectrum"].item() > 0.1 and flat["pose"].item() < 1e-10
