"""Pose losses that are blind to the phase of fast motion (train.prior_loss, train.phase_blind_hz).

The action-agnostic encoder pools over time, so z barely says where in its cycle a window's motion
starts, and a prior z says nothing at all. Pose L2 to the window then has one optimum for a fast
periodic motion: its average over phases, i.e. no oscillation (a wave turns into a raised hand, the
confusion the compliance test found; the decoded wrists move at a third of the real speed).

These losses compare the temporal Fourier spectra of recon and target per channel: the bins below
`phase_bins` as complex numbers (phase and magnitude: the slow motion, which z does fix), the bins
from `phase_bins` up by magnitude only (invariant to a circular shift in time). phase_bins = 1
compares only the per-channel mean exactly: the loss of windows decoded from a prior z.
"""
import torch


def spectral_pose_loss(recon: torch.Tensor, motion: torch.Tensor, phase_bins: int = 1) -> torch.Tensor:
    """recon, motion [B, T, C] -> [B]: mean over channels and rfft bins of |X̂_f - X_f|^2 / T for
    f < phase_bins plus (|X̂_f| - |X_f|)^2 / T for f >= phase_bins.

    With phase_bins above every bin this is (up to the one-sided spectrum's weighting) pose L2;
    with phase_bins = 1 a circularly shifted copy of the target costs nothing.
    """
    if recon.shape != motion.shape or recon.dim() != 3:
        raise ValueError(f"expected two [B, T, C] tensors of one shape, got {tuple(recon.shape)} and {tuple(motion.shape)}")
    if phase_bins < 1:
        raise ValueError(f"phase_bins must be >= 1 (bin 0, the mean, is always compared exactly), got {phase_bins}")
    spec_r = torch.fft.rfft(recon, dim=1) / recon.shape[1] ** 0.5
    spec_m = torch.fft.rfft(motion, dim=1) / motion.shape[1] ** 0.5
    k = min(phase_bins, spec_r.shape[1])
    exact = (spec_r[:, :k] - spec_m[:, :k]).abs() ** 2
    blind = (spec_r[:, k:].abs() - spec_m[:, k:].abs()) ** 2
    return torch.cat((exact, blind), dim=1).mean((1, 2))


def shift_invariant_loss(recon: torch.Tensor, motion: torch.Tensor) -> torch.Tensor:
    """[B, T, C] x 2 -> [B]: the per-channel means compared exactly, every other bin by magnitude."""
    return spectral_pose_loss(recon, motion, phase_bins=1)


def phase_bins_for(hz: float, frames: int, fps: float) -> int:
    """The first rfft bin at or above `hz` for a window of `frames` at `fps` (bin k is k * fps / frames Hz)."""
    return max(1, int(-(-hz * frames // fps)))
