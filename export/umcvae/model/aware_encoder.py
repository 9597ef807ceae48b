"""The action-aware encoder (AAWE, paper 3.1): label joint, gating-adjacency GCN (GAGCN), temporal convs."""
from __future__ import annotations

import torch
import torch.nn as nn
import torch.nn.functional as F

from umcvae.model.config import ModelConfig


class GAGCNLayer(nn.Module):
    """Gating-adjacency graph conv: x [B, T, V, C_in] -> [B, T, V, C_out] (channels last).

    K learned adjacency tensors A_k [T, V, V] (one V x V matrix per frame) are mixed per sample
    with softmax weights from a gating MLP (2 hidden layers, ELU, dropout); then graph
    aggregation, a 1x1 conv (a Linear over channels), batch norm, a residual and PReLU.
    """

    def __init__(self, c_in: int, c_out: int, frames: int, nodes: int, cfg: ModelConfig):
        super().__init__()
        k = cfg.gagcn_num_adjacency
        eye = torch.eye(nodes).expand(k, frames, nodes, nodes)
        self.adjacency = nn.Parameter(eye + 0.01 * torch.randn(k, frames, nodes, nodes))
        self.gate_squeeze = nn.Linear(c_in, cfg.gagcn_gating_channels)
        self.gate = nn.Sequential(
            nn.Flatten(),
            nn.Linear(cfg.gagcn_gating_channels * frames * nodes, cfg.gagcn_gating_hidden), nn.ELU(),
            nn.Dropout(cfg.gagcn_gating_dropout),
            nn.Linear(cfg.gagcn_gating_hidden, cfg.gagcn_gating_hidden), nn.ELU(),
            nn.Dropout(cfg.gagcn_gating_dropout),
            nn.Linear(cfg.gagcn_gating_hidden, k),
        )
        self.mix = nn.Linear(c_in, c_out)
        self.norm = nn.BatchNorm1d(c_out)
        self.residual = nn.Identity() if c_in == c_out else nn.Linear(c_in, c_out, bias=False)
        self.act = nn.PReLU()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        weights = torch.softmax(self.gate(self.gate_squeeze(x)), dim=-1)  # [B, K]
        adj = torch.einsum("bk,ktvw->btwv", weights, self.adjacency)  # [B, T, W, V] (transposed)
        h = self.mix(torch.matmul(adj, x))  # aggregate over source nodes v, then mix channels
        h = self.norm(h.reshape(-1, h.shape[-1])).reshape(h.shape)
        return self.act(h + self.residual(x))


class ActionAwareEncoder(nn.Module):
    """Psi_AAWE = Psi^t(Psi^s(X^l)): motion [B, T, 147], action [B] -> f_st [B, C].

    Label-motion fusion: the 24 joint rotations (6D) and the root translation (as ACTOR's
    25th row [tx, ty, tz, 0, 0, 0]) are graph nodes; the label, embedded to a 6-vector (the
    width of a joint's features), is appended on every frame as a 26th "label joint".
    T must equal cfg.window_frames (the adjacency tensors are per frame).
    """

    def __init__(self, cfg: ModelConfig):
        super().__init__()
        self.frames = cfg.window_frames
        self.nodes = cfg.num_joints + 2  # joints + translation + label joint
        self.label_joint = nn.Embedding(cfg.num_actions, 6)
        ch = cfg.aawe_node_channels
        self.spatial = nn.Sequential(*(
            GAGCNLayer(ch[i], ch[i + 1], self.frames, self.nodes, cfg) for i in range(len(ch) - 1)
        ))
        temporal, width = [], ch[-1] * self.nodes
        for _ in range(cfg.aawe_temporal_layers):
            temporal += [nn.Conv1d(width, cfg.aawe_temporal_channels, cfg.aawe_temporal_kernel,
                                   padding=cfg.aawe_temporal_kernel // 2, padding_mode="reflect"),
                         nn.GELU()]
            width = cfg.aawe_temporal_channels
        self.temporal = nn.Sequential(*temporal)
        # f_st is normalised so the FiLM generator's gamma, beta stay at the scale of z: without
        # it f_st grew to std ~15 in training, z' to ~10 and the first GRU's gates saturated.
        self.output_norm = nn.LayerNorm(width, elementwise_affine=False) if cfg.aawe_output_norm else nn.Identity()
        self.out_channels = width

    def label_motion_fusion(self, motion: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """[B, T, 147], [B] -> labelled poses X^l [B, T, 26, 6]."""
        b, t, _ = motion.shape
        joints = motion[..., : 6 * (self.nodes - 2)].reshape(b, t, self.nodes - 2, 6)
        trans = F.pad(motion[..., 6 * (self.nodes - 2):], (0, 3)).unsqueeze(2)
        label = self.label_joint(action)[:, None, None, :].expand(b, t, 1, 6)
        return torch.cat((joints, trans, label), dim=2)

    def forward(self, motion: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        if motion.shape[1] != self.frames:
            raise ValueError(f"the AAWE reads {self.frames}-frame windows, got {motion.shape[1]} frames")
        h = self.spatial(self.label_motion_fusion(motion, action))  # [B, T, V, C]
        b, t, v, c = h.shape
        h = h.reshape(b, t, v * c).transpose(1, 2)  # [B, V*C, T] for the temporal convs
        return self.output_norm(self.temporal(h).mean(dim=2))  # f_st [B, C]


class FiLMGenerator(nn.Module):
    """Phi: one Linear, f_st [B, C] -> gamma, beta [B, latent_dim].

    The gamma half of the bias starts at 1 and the weights small, so training starts from
    z' ~ z (the modulation learns to deviate from identity instead of starting at zero).
    """

    def __init__(self, in_channels: int, latent_dim: int, gamma_dropout: float = 0.0):
        super().__init__()
        self.linear = nn.Linear(in_channels, 2 * latent_dim)
        self.latent_dim = latent_dim
        self.gamma_dropout = nn.Dropout(gamma_dropout)
        with torch.no_grad():
            self.linear.weight.mul_(0.1)
            self.linear.bias.zero_()
            self.linear.bias[:latent_dim].fill_(1.0)

    def forward(self, f_st: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        gamma, beta = self.linear(f_st).split(self.latent_dim, dim=-1)
        return self.gamma_dropout(gamma), beta


class ActionBias(nn.Module):
    """Ablation "w/o FiLM": ACTOR's learned per-action bias, z' = z + b_action (gamma = 1)."""

    def __init__(self, num_actions: int, latent_dim: int):
        super().__init__()
        self.bias = nn.Embedding(num_actions, latent_dim)
        nn.init.normal_(self.bias.weight, std=0.1)

    def forward(self, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        beta = self.bias(action)
        return torch.ones_like(beta), beta
