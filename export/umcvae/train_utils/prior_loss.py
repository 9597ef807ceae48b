"""The loss of the windows decoded from a prior z (train.prior_loss "spectrum"): blind to their phase.

A prior z says nothing about where in its cycle a window's motion starts, so pose L2 to the window
has one optimum for a periodic motion: its average over phases, i.e. no oscillation (a wave turns
into a raised hand, a walk into a glide). This loss compares the temporal Fourier spectra of recon
and target per channel: the mean (bin 0) exactly, every other bin by magnitude only, so a
circularly shifted copy of the target costs nothing.
"""
import torch


def shift_invariant_loss(recon: torch.Tensor, motion: torch.Tensor) -> torch.Tensor:
    """recon, motion [B, T, C] -> [B]: mean over channels and rfft bins of |X̂_0 - X_0|^2 / T for
    the mean and (|X̂_f| - |X_f|)^2 / T for every f >= 1."""
    if recon.shape != motion.shape or recon.dim() != 3:
        raise ValueError(f"expected two [B, T, C] tensors of one shape, got {tuple(recon.shape)} and {tuple(motion.shape)}")
    spec_r = torch.fft.rfft(recon, dim=1) / recon.shape[1] ** 0.5
    spec_m = torch.fft.rfft(motion, dim=1) / motion.shape[1] ** 0.5
    exact = (spec_r[:, :1] - spec_m[:, :1]).abs() ** 2
    blind = (spec_r[:, 1:].abs() - spec_m[:, 1:].abs()) ** 2
    return torch.cat((exact, blind), dim=1).mean((1, 2))
