"""The aligned pose target (train.align_frames): score a decoded window against the real window
that starts 0..K frames later and fits it best, not only against the window the encoder read.

Why: z (and a prior z always) says little of where in its cycle a step or a swing starts, and pose
L2 to one fixed window then has one optimum for periodic motion, the average over phases: feet
side by side, a raised hand that holds still (docs/experiments.md, "Limb dynamics"). With the
target free to slide by up to a cycle, a motion of the right size at any phase costs nothing, and
unlike a per-channel spectrum magnitude loss every joint keeps its timing relative to the others
(the two legs stay in opposite phase), because the whole body slides together.
"""
from __future__ import annotations

import torch


def aligned_target(recon: torch.Tensor, targets: torch.Tensor, valid: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """recon [B, T, C] (the choice takes no gradient), targets [B, K + 1, T, C], valid [B, K + 1]
    -> (the valid target of least pose MSE per window [B, T, C], its shift [B] in frames)."""
    if targets.dim() != 4 or targets.shape[0] != recon.shape[0] or targets.shape[2:] != recon.shape[1:]:
        raise ValueError(f"expected targets [B, K + 1, T, C] for recon {tuple(recon.shape)}, got {tuple(targets.shape)}")
    if valid.shape != targets.shape[:2] or not bool(valid[:, 0].all()):
        raise ValueError("valid must be [B, K + 1] with the shift-0 target valid in every row")
    with torch.no_grad():
        cost = ((recon.detach()[:, None] - targets) ** 2).mean((2, 3))
        shift = cost.masked_fill(~valid, float("inf")).argmin(dim=1)
    return targets[torch.arange(len(shift)), shift], shift
