"""The loss of windows decoded from a prior z (train.prior_z_rate, train.prior_loss "spectrum").

Such a z is drawn independently of the window, so the decoder cannot know where in its cycle the
target motion starts. Pose L2 to the window then has one optimum: the average over phases, which
for a periodic action is no oscillation at all (a wave turns into a raised hand, the confusion the
compliance test found). This loss compares only what a decoder can get right without the phase:
each channel's mean over time, and the magnitude of its temporal Fourier spectrum around that
mean (invariant to a circular shift in time).
"""
import torch


def shift_invariant_loss(recon: torch.Tensor, motion: torch.Tensor) -> torch.Tensor:
    """recon, motion [B, T, C] -> [B]: L2 of the per-channel means plus L2 of the per-channel
    spectrum magnitudes |rfft_t(x - mean)| / sqrt(T), averaged over channels and frequencies.

    For a recon equal to the target both terms are 0; for a recon that is the target shifted
    circularly in time the loss is 0 too, where pose L2 would be up to twice the signal's power.
    """
    if recon.shape != motion.shape or recon.dim() != 3:
        raise ValueError(f"expected two [B, T, C] tensors of one shape, got {tuple(recon.shape)} and {tuple(motion.shape)}")
    frames = recon.shape[1]
    mean_r, mean_m = recon.mean(1, keepdim=True), motion.mean(1, keepdim=True)
    spec_r = torch.fft.rfft(recon - mean_r, dim=1).abs() / frames ** 0.5
    spec_m = torch.fft.rfft(motion - mean_m, dim=1).abs() / frames ** 0.5
    return ((mean_r - mean_m) ** 2).mean((1, 2)) + ((spec_r - spec_m) ** 2).mean((1, 2))
