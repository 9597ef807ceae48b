"""UM-CVAE (Zhong et al., ECCV 2022, section 3.1 and Fig. 2) in one file.

The classes map onto the boxes of Fig. 2:

    ActionAgnosticEncoder (AAGE)   motion -> mu, logvar      6 temporal convs, instance norm 3|4
    ActionAwareEncoder   (AAWE)   motion + label -> f_st     label joint, GAGCN, temporal convs
      GAGCNLayer                  one gating-adjacency graph conv (Zhong et al., CVPR 2022)
    FiLMGenerator        (Phi)    f_st -> gamma, beta        one Linear to 2 * latent_dim
    ActionBias                    the "w/o FiLM" ablation: ACTOR's per-action bias (gamma = 1)
    TemporalDecoder               z, gamma, beta, T -> motion   time encoding, Linear, 4 GRUs,
                                  latent reinforcement (z ADDED to the inputs of GRUs 2..4),
                                  optionally the dynamics switches (ours, see ModelConfig)
    UMCVAE                        the whole CVAE used for training
    model_config_of               a checkpoint's model config, with the defaults of older files

Shapes: B batch, T frames, 147 pose channels (see umcvae.skeleton: 24 x 6D + root translation).
"""
from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field

import torch
import torch.nn as nn
import torch.nn.functional as F

from umcvae.skeleton import NUM_JOINTS, POSE_CHANNELS

MODULATIONS = ("film", "bias")
AAGE_READOUTS = ("first_step", "all_steps")
DECODER_INPUTS = ("linear", "mlp")


@dataclass
class ModelConfig:
    """Every hyper-parameter of the network, with the defaults used for bandai10.

    Sizes that differ from the authors' code (method-notes.md) are chosen for the 2-core CPU
    budget; each such field says so.
    """

    num_actions: int = 10
    pose_channels: int = POSE_CHANNELS  # 147
    num_joints: int = NUM_JOINTS  # 24 (translation becomes a 25th node in the AAWE)
    window_frames: int = 64  # training window; the AAWE's adjacency tensors are per frame
    latent_dim: int = 256

    # AAGE: six temporal convs (kernels 15, 15, 7, 7, 1, 1, stride 2, reflect padding, GELU)
    aage_channels: tuple = (128, 128, 256, 256, 256, 256)
    aage_kernels: tuple = (15, 15, 7, 7, 1, 1)
    aage_stride: int = 2
    instance_norm: bool = True  # ablation "w/o IN" sets False
    # How mu, logvar are read from the conv stack. "first_step" (the paper and the authors' code):
    # the two kernel-1 stride-2 convs keep output step 0 of the 4th layer, whose reflect-padded
    # receptive field sees the window unevenly. "all_steps" (ours): the last two convs keep the
    # time resolution (stride 1) and the heads read every step of it, flattened (adaptively pooled
    # to 4 steps for windows other than 64 frames), so z can say where in the window each swing is.
    aage_readout: str = "first_step"
    # Ours: mu and logvar also get a Linear of the window itself, instance-normalised (each channel
    # minus its mean over the window, over its std) and averaged over pairs of frames: a path that
    # carries the phase of each step and swing to z from the first step of training.
    aage_window_skip: bool = False

    # Modulation: "film" (the paper) or "bias" (ablation "w/o FiLM": ACTOR's action bias,
    # no AAWE, the label is given to the AAGE, no instance norm)
    modulation: str = "film"

    # AAWE. Code widths are 6 -> 64 -> 256 -> 64 -> 6 per node; narrower by default for CPU.
    aawe_node_channels: tuple = (6, 32, 64, 32, 6)
    gagcn_num_adjacency: int = 4  # K
    # The code's gating MLP reads the whole flattened layer input (C*T*V values: up to 426k);
    # here a learned 1x1 conv first squeezes each node to this many channels (CPU/size budget).
    gagcn_gating_channels: int = 1
    gagcn_gating_hidden: int = 128  # code: 256; halved to keep the checkpoint < 25 MB
    gagcn_gating_dropout: float = 0.1
    aawe_temporal_channels: int = 128
    aawe_temporal_kernel: int = 15
    aawe_temporal_layers: int = 2
    aawe_output_norm: bool = True  # LayerNorm (no affine) on f_st before the FiLM generator
    film_gamma_dropout: float = 0.0  # the authors' code applies dropout to gamma in training

    # Temporal decoder
    decoder_hidden: int = 256  # must equal latent_dim for latent reinforcement (z is added)
    decoder_gru_layers: int = 4
    time_encoding_dim: int = 256
    time_encoding_max_period: float = 10000.0
    latent_reinforcement: bool = True  # ablation "w/o LR" sets False
    # Ours, off for the paper's decoder (docs/experiments.md has the measured effect of each):
    # "mlp": the GRUs' input is a per-frame MLP (two GELU layers) of [z'; TE(t)], not one Linear,
    # so z' and t interact nonlinearly before the recurrence (the fast-learning per-frame path).
    decoder_input: str = "linear"
    # Each GRU adds to a residual stream (h = h + GRU(LayerNorm(h) [+ z])) instead of replacing it,
    # so the input's temporal detail reaches the output through no recurrence at all at the start.
    decoder_residual: bool = False
    # Each GRU's initial hidden state is tanh(Linear(z')) instead of zeros.
    decoder_initial_state: bool = False

    def __post_init__(self):
        for name in ("aage_channels", "aage_kernels", "aawe_node_channels"):
            setattr(self, name, tuple(int(v) for v in getattr(self, name)))
        if self.modulation not in MODULATIONS:
            raise ValueError(f"model.modulation must be one of {MODULATIONS}, got {self.modulation!r}")
        if self.aage_readout not in AAGE_READOUTS:
            raise ValueError(f"model.aage_readout must be one of {AAGE_READOUTS}, got {self.aage_readout!r}")
        if self.decoder_input not in DECODER_INPUTS:
            raise ValueError(f"model.decoder_input must be one of {DECODER_INPUTS}, got {self.decoder_input!r}")
        if len(self.aage_channels) != 6 or len(self.aage_kernels) != 6:
            raise ValueError("the AAGE has 6 temporal conv layers: aage_channels and aage_kernels need 6 values")
        if any(k < 1 or k % 2 == 0 for k in self.aage_kernels):
            raise ValueError(f"aage_kernels must be odd and >= 1, got {self.aage_kernels}")
        if self.aawe_node_channels[0] != 6:
            raise ValueError("aawe_node_channels must start with 6 (one 6D rotation per node)")
        if len(self.aawe_node_channels) < 2:
            raise ValueError("aawe_node_channels needs at least 2 values (one GAGCN layer)")
        positive = ("num_actions", "latent_dim", "window_frames", "gagcn_num_adjacency",
                    "gagcn_gating_channels", "gagcn_gating_hidden", "aawe_temporal_channels",
                    "aawe_temporal_kernel", "aawe_temporal_layers", "decoder_hidden",
                    "decoder_gru_layers", "time_encoding_dim", "aage_stride")
        for name in positive:
            if int(getattr(self, name)) < 1:
                raise ValueError(f"model.{name} must be >= 1, got {getattr(self, name)}")
        if self.time_encoding_dim % 2:
            raise ValueError("time_encoding_dim must be even (sin and cos pairs)")
        if self.latent_reinforcement and self.decoder_hidden != self.latent_dim:
            raise ValueError("latent reinforcement adds z to the GRU inputs: decoder_hidden must equal latent_dim")
        for name in ("gagcn_gating_dropout", "film_gamma_dropout"):
            if not 0.0 <= getattr(self, name) < 1.0:
                raise ValueError(f"model.{name} must be in [0, 1), got {getattr(self, name)}")
        if self.pose_channels != self.num_joints * 6 + 3:
            raise ValueError("pose_channels must be num_joints * 6 + 3")

    @property
    def uses_aawe(self) -> bool:
        return self.modulation == "film"

    @property
    def uses_instance_norm(self) -> bool:
        # "w/o FiLM" (ACTOR-style) has no instance norm by definition of the ablation
        return self.instance_norm and self.modulation == "film"

    def to_dict(self) -> dict:
        return {k: list(v) if isinstance(v, tuple) else v for k, v in dataclasses.asdict(self).items()}

    @classmethod
    def from_dict(cls, d: dict) -> "ModelConfig":
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(f"unknown model config key(s) {unknown}; known keys: {sorted(known)}")
        return cls(**d)


# --------------------------------------------------------------------------------------------
# Action-agnostic encoder (AAGE)
# --------------------------------------------------------------------------------------------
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


# --------------------------------------------------------------------------------------------
# Action-aware encoder (AAWE): label-motion fusion, GAGCN, TCN
# --------------------------------------------------------------------------------------------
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


# --------------------------------------------------------------------------------------------
# Temporal decoder
# --------------------------------------------------------------------------------------------
def film(z: torch.Tensor, gamma: torch.Tensor, beta: torch.Tensor) -> torch.Tensor:
    """Eq. (3): z' = gamma * z + beta."""
    return gamma * z + beta


class TemporalDecoder(nn.Module):
    """z [B, D], gamma [B, D], beta [B, D], length (int64 tensor [1] = T) -> motion [B, T, 147].

    gamma and beta may also be per-frame schedules [B, T, D] (ours: a sequence of actions decoded in
    one pass, the modulation changing from frame to frame); a constant schedule is the [B, D] path.

    z' = gamma * z + beta is repeated over the T frames next to a sinusoidal time encoding of
    t = 0..T-1, projected by a Linear, and decoded by four separate GRU layers. Latent
    reinforcement ADDS the unmodulated z to the inputs of GRU layers 2, 3 and 4, keeping the
    decoder's attention on z (paper 3.1). The time encoding is built from torch.arange(length[0])
    so that a traced/ONNX graph keeps T dynamic.
    """

    def __init__(self, cfg: ModelConfig):
        super().__init__()
        self.latent_reinforcement = cfg.latent_reinforcement
        half = cfg.time_encoding_dim // 2
        inv_freq = torch.exp(-math.log(cfg.time_encoding_max_period) * torch.arange(half) / half)
        self.register_buffer("inv_freq", inv_freq, persistent=False)
        self.z_to_input = nn.Linear(cfg.latent_dim, cfg.decoder_hidden)
        self.time_to_input = nn.Linear(cfg.time_encoding_dim, cfg.decoder_hidden, bias=False)
        self.input_mlp = None
        if cfg.decoder_input == "mlp":  # the first Linear is z_to_input + time_to_input, as above
            self.input_mlp = nn.Sequential(nn.GELU(), nn.Linear(cfg.decoder_hidden, cfg.decoder_hidden), nn.GELU(),
                                           nn.Linear(cfg.decoder_hidden, cfg.decoder_hidden))
        self.residual = cfg.decoder_residual
        self.norms = nn.ModuleList(nn.LayerNorm(cfg.decoder_hidden) for _ in range(cfg.decoder_gru_layers)) \
            if cfg.decoder_residual else None
        self.initial_state = nn.Linear(cfg.latent_dim, cfg.decoder_hidden * cfg.decoder_gru_layers) \
            if cfg.decoder_initial_state else None
        self.grus = nn.ModuleList(
            nn.GRU(cfg.decoder_hidden, cfg.decoder_hidden, batch_first=True)
            for _ in range(cfg.decoder_gru_layers)
        )
        self.to_pose = nn.Linear(cfg.decoder_hidden, cfg.pose_channels)

    def time_encoding(self, length: torch.Tensor) -> torch.Tensor:
        """length int64 [1] -> [T, time_encoding_dim] (sin then cos)."""
        t = torch.arange(length[0], device=self.inv_freq.device).to(self.inv_freq.dtype)
        angles = t[:, None] * self.inv_freq[None, :]
        return torch.cat((torch.sin(angles), torch.cos(angles)), dim=1)

    def forward(self, z: torch.Tensor, gamma: torch.Tensor, beta: torch.Tensor,
                length: torch.Tensor) -> torch.Tensor:
        if gamma.dim() == 3:  # per-frame schedules [B, T, D]
            return self.decode_modulated(film(z[:, None, :], gamma, beta), z, length)
        return self.decode_modulated(film(z, gamma, beta), z, length)

    def decode_modulated(self, z_mod: torch.Tensor, z: torch.Tensor, length: torch.Tensor) -> torch.Tensor:
        """The decoder after FiLM: z' [B, D] or per frame [B, T, D] (modulated), z [B, D] (for
        latent reinforcement)."""
        # Linear([z'; TE(t)]) written as two Linears so a constant z' is broadcast over T without a repeat
        te = self.time_encoding(length)
        per_frame = lambda x: x if z_mod.dim() == 3 else x[:, None, :]  # noqa: E731
        h = per_frame(self.z_to_input(z_mod)) + self.time_to_input(te)[None, :, :]
        if self.input_mlp is not None:
            h = self.input_mlp(h)
        h0 = None
        if self.initial_state is not None:  # [layers, B, H], from the first frame's z'
            first = z_mod[:, 0] if z_mod.dim() == 3 else z_mod
            h0 = torch.tanh(self.initial_state(first)).reshape(z.shape[0], len(self.grus), -1).transpose(0, 1)
        for i, gru in enumerate(self.grus):
            x = self.norms[i](h) if self.residual else h
            if i > 0 and self.latent_reinforcement:
                x = x + z[:, None, :]
            y, _ = gru(x, None if h0 is None else h0[i:i + 1].contiguous())
            h = h + y if self.residual else y
        return self.to_pose(h)


def constant_schedule(film_rows: torch.Tensor, frames: int) -> torch.Tensor:
    """gamma or beta [B, D] -> the per-frame schedule [B, T, D] of one clip (the same row every frame)."""
    return film_rows[:, None, :].expand(-1, int(frames), -1).contiguous()


def length_tensor(frames: int) -> torch.Tensor:
    """The decoder's length input: int64 tensor of shape [1]."""
    return torch.tensor([int(frames)], dtype=torch.int64)


# --------------------------------------------------------------------------------------------
# The whole model
# --------------------------------------------------------------------------------------------
class UMCVAE(nn.Module):
    def __init__(self, cfg: ModelConfig):
        super().__init__()
        self.cfg = cfg
        if cfg.uses_aawe:
            self.action_agnostic_encoder = ActionAgnosticEncoder(cfg)
            self.action_aware_encoder = ActionAwareEncoder(cfg)
            self.film_generator = FiLMGenerator(self.action_aware_encoder.out_channels, cfg.latent_dim,
                                                cfg.film_gamma_dropout)
        else:  # ACTOR-style: the encoder sees motion + one-hot label, modulation is a bias
            self.action_agnostic_encoder = ActionAgnosticEncoder(cfg, extra_in_channels=cfg.num_actions)
            self.action_bias = ActionBias(cfg.num_actions, cfg.latent_dim)
        self.decoder = TemporalDecoder(cfg)

    def encode(self, motion: torch.Tensor, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """-> mu, logvar [B, D]."""
        x = motion
        if not self.cfg.uses_aawe:
            onehot = F.one_hot(action, self.cfg.num_actions).to(motion.dtype)
            x = torch.cat((motion, onehot[:, None, :].expand(-1, motion.shape[1], -1)), dim=2)
        return self.action_agnostic_encoder(x)

    def modulation(self, motion: torch.Tensor | None, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """FiLM parameters gamma, beta [B, D] (motion is unused in the bias ablation)."""
        if self.cfg.uses_aawe:
            return self.film_generator(self.action_aware_encoder(motion, action))
        return self.action_bias(action)

    def forward(self, motion: torch.Tensor, action: torch.Tensor, prior_z_rate: float = 0.0) -> dict:
        """Training pass on windows motion [B, T, 147], action [B] -> dict with recon, mu, logvar, ...

        prior_z_rate (training only): the fraction of windows whose z is replaced by a fresh
        draw from the prior N(0, I), so the decoder is trained on the inference path itself
        (prior z + the window's FiLM parameters) and must read the action from FiLM.
        """
        mu, logvar = self.encode(motion, action)
        z = mu + torch.randn_like(mu) * torch.exp(0.5 * logvar) if self.training else mu
        from_prior = None
        if self.training and prior_z_rate > 0:
            from_prior = torch.rand(z.shape[0]) < prior_z_rate
            z = torch.where(from_prior[:, None], torch.randn_like(z), z)
        gamma, beta = self.modulation(motion, action)
        recon = self.decoder(z, gamma, beta, length_tensor(motion.shape[1]))
        return {"recon": recon, "mu": mu, "logvar": logvar, "z": z, "gamma": gamma, "beta": beta,
                "from_prior": from_prior}

    @torch.no_grad()
    def generate(self, gamma: torch.Tensor, beta: torch.Tensor, frames: int,
                 generator: torch.Generator | None = None) -> torch.Tensor:
        """Paper 3.1 inference: z ~ N(0, I) modulated by bank entries gamma, beta [B, D] -> [B, T, 147]."""
        z = torch.randn(gamma.shape, generator=generator, dtype=gamma.dtype)
        return self.decoder(z, gamma, beta, length_tensor(frames))


def count_parameters(module: nn.Module) -> int:
    return sum(p.numel() for p in module.parameters())


# Fields added after checkpoints were committed, with the value those checkpoints were trained with.
_OLDER_CHECKPOINT_DEFAULTS = {"aawe_output_norm": False}
# Fields removed since (options no shipped or ablation model uses; docs/experiments.md): a checkpoint
# that has one at this value is read without it, any other value is a model this code cannot build.
_RETIRED_FIELDS = {"latent_time_modulation": False}


def model_config_of(ckpt: dict) -> ModelConfig:
    """The ModelConfig a release or run checkpoint was trained with (older files lack newer fields)."""
    cfg_dict = dict(ckpt["config"]["model"] if "model" in ckpt["config"] else ckpt["config"])
    for key, value in _OLDER_CHECKPOINT_DEFAULTS.items():
        cfg_dict.setdefault(key, value)
    for key, value in _RETIRED_FIELDS.items():
        if key in cfg_dict and cfg_dict.pop(key) != value:
            raise ValueError(f"the checkpoint's model uses {key}, an option this code no longer has "
                             "(docs/experiments.md names the commit that does)")
    return ModelConfig.from_dict(cfg_dict)


def model_from_checkpoint(path, map_location="cpu") -> tuple[UMCVAE, dict]:
    """Load a release or training checkpoint -> (model in eval mode, checkpoint dict), weights
    only; CheckpointError naming the file when it is damaged or another kind of checkpoint."""
    from umcvae.errors import first_line
    from umcvae.io_utils import CheckpointError, load_checkpoint
    ckpt = load_checkpoint(path, "a UM-CVAE model checkpoint", map_location=map_location)
    try:
        model = UMCVAE(model_config_of(ckpt))
        model.load_state_dict(ckpt["model"])
    except (AttributeError, KeyError, TypeError, ValueError, RuntimeError) as e:
        raise CheckpointError(path, f"is not a UM-CVAE model checkpoint ({type(e).__name__}: {first_line(e)})") from e
    model.eval()
    return model, ckpt


if __name__ == "__main__":
    m = UMCVAE(ModelConfig())
    print(json.dumps({name: count_parameters(child) for name, child in m.named_children()}, indent=1))
