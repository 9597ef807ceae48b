"""The action-agnostic encoder (AAGE, paper 3.1): temporal convs with instance norm -> mu, logvar."""
from __future__ import annotations

import torch
import torch.nn as nn
import torch.nn.functional as F

from umcvae.model.config import ModelConfig


class ActionAgnosticEncoder(nn.Module):
    """Psi_AAGE: motion [B, T, 147] (+ optional label channels) -> mu, logvar [B, latent_dim].

    Six stride-2 temporal convs halve time six times (64 -> 1). Instance norm between the
    3rd and 4th layer normalises each channel over time per sample, removing the per-sequence
    statistics that carry most of the action identity (paper 3.1).
    """

    def __init__(self, cfg: ModelConfig, extra_in_channels: int = 0):
        super().__init__()
        widths = (cfg.pose_channels + extra_in_channels,) + cfg.aage_channels
        self.all_steps = cfg.aage_readout == "all_steps"
        strides = [cfg.aage_stride] * 6
        if self.all_steps:
            strides[4:] = [1, 1]
        self.convs = nn.ModuleList(
            nn.Conv1d(widths[i], widths[i + 1], cfg.aage_kernels[i], stride=strides[i],
                      padding=cfg.aage_kernels[i] // 2, padding_mode="reflect")
            for i in range(6)
        )
        self.instance_norm = nn.InstanceNorm1d(widths[3], affine=False) if cfg.uses_instance_norm else nn.Identity()
        # "all_steps": the 64-frame window leaves 64 / stride^4 steps; other lengths are pooled to that
        self.readout_steps = max(1, cfg.window_frames // cfg.aage_stride ** 4) if self.all_steps else 1
        head_in = widths[-1] * self.readout_steps
        self.to_mu = nn.Linear(head_in, cfg.latent_dim)
        self.to_logvar = nn.Linear(head_in, cfg.latent_dim)
        self.window_steps = cfg.window_frames // 2
        self.window_skip = nn.Linear(widths[0] * self.window_steps, 2 * cfg.latent_dim) if cfg.aage_window_skip else None

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        h = x.transpose(1, 2)  # [B, C, T]
        skip = None
        if self.window_skip is not None:
            w = F.adaptive_avg_pool1d(F.instance_norm(h), self.window_steps).flatten(1)
            skip = self.window_skip(w).chunk(2, dim=1)
        for i, conv in enumerate(self.convs):
            if i == 3:
                h = self.instance_norm(h)  # between layers 3 and 4
            h = F.gelu(conv(h))
        if self.all_steps:
            if h.shape[2] != self.readout_steps:
                h = F.adaptive_avg_pool1d(h, self.readout_steps)
            h = h.flatten(1)
        else:
            h = h.mean(dim=2)  # 1 frame left for T = 64; pooled for other lengths
        if skip is not None:
            return self.to_mu(h) + skip[0], self.to_logvar(h) + skip[1]
        return self.to_mu(h), self.to_logvar(h)
