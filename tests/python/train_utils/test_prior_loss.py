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
