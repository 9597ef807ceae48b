"""The temporal decoder (paper 3.1): time encoding, stacked GRUs with latent reinforcement, any length T."""
from __future__ import annotations

import math

import torch
import torch.nn as nn

from umcvae.model.config import ModelConfig

# decoder_root "heading": the largest turn a frame (radians; 5.7 degrees, 115 degrees a second at 20 fps;
# a real 90-degree turn takes 40-60 frames)
MAX_TURN = 0.1


def film(z: torch.Tensor, gamma: torch.Tensor, beta: torch.Tensor) -> torch.Tensor:
    """Eq. (3): z' = gamma * z + beta."""
    return gamma * z + beta


class TemporalDecoder(nn.Module):
    """z [B, D], gamma [B, D], beta [B, D], length (int64 tensor [1] = T) -> motion [B, T, 147].

    gamma and beta may also be per-frame schedules [B, T, D] (ours: a sequence of actions decoded in
    one pass, the modulation changing from frame to frame; length None: T = their second axis); a
    constant schedule is the [B, D] path. Every frame's time is t = 0..T-1, one clock for a clip
    and for a whole sequence.

    z' = gamma * z + beta is repeated over the T frames next to a sinusoidal time encoding of
    t = 0..T-1, projected by a Linear (model.decoder_input "mlp": a per-frame MLP), and decoded by
    model.decoder_gru_layers separate GRU layers (the paper: four; the shipped config: two, adding to
    a residual stream with model.decoder_residual). Latent reinforcement ADDS the unmodulated z to
    the inputs of every GRU layer after the first, keeping the decoder's attention on z (paper 3.1). The time encoding is built from torch.arange(length[0])
    so that a traced/ONNX graph keeps T dynamic.
    """

    def __init__(self, cfg: ModelConfig):
        super().__init__()
        self.latent_reinforcement = cfg.latent_reinforcement
        half = cfg.time_encoding_dim // 2
        if cfg.time_encoding_period:  # harmonics of one period: TE(t + P) = TE(t)
            period = cfg.time_encoding_period
            inv_freq = 2 * math.pi * (torch.arange(half) % periodic_harmonics(period) + 1) / period
        else:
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
        self.root_steps = cfg.decoder_root in ("velocity", "heading")
        self.root_xz = (cfg.num_joints * 6, cfg.num_joints * 6 + 2)  # the root translation's X and Z channels
        # decoder_root "heading": the root's turn per frame (radians about +Y), zero at first (no turn)
        self.to_turn = nn.Linear(cfg.decoder_hidden, 1) if cfg.decoder_root == "heading" else None
        if self.to_turn is not None:
            nn.init.zeros_(self.to_turn.weight)
            nn.init.zeros_(self.to_turn.bias)
        if self.root_steps:  # start from standing still: a random step bias, summed, drifts metres per clip
            with torch.no_grad():
                for c in self.root_xz:
                    self.to_pose.weight[c].zero_()
                    self.to_pose.bias[c].zero_()

    def encode_time(self, t: torch.Tensor) -> torch.Tensor:
        """[T] time indices -> [T, time_encoding_dim] (sin then cos)."""
        angles = t.to(self.inv_freq.dtype)[:, None] * self.inv_freq[None, :]
        return torch.cat((torch.sin(angles), torch.cos(angles)), dim=1)

    def time_encoding(self, length: torch.Tensor | int) -> torch.Tensor:
        """length int64 [1] or int (a traced graph: a 0-dim size) -> TE(t) for t = 0..T-1, [T, time_encoding_dim]."""
        frames = length[0] if torch.is_tensor(length) and length.dim() == 1 else length
        return self.encode_time(torch.arange(frames, device=self.inv_freq.device))

    def forward(self, z: torch.Tensor, gamma: torch.Tensor, beta: torch.Tensor,
                length: torch.Tensor | None) -> torch.Tensor:
        if gamma.dim() == 3:  # per-frame schedules [B, T, D]
            return self.decode_modulated(film(z[:, None, :], gamma, beta), z, length)
        return self.decode_modulated(film(z, gamma, beta), z, length)

    def decode_modulated(self, z_mod: torch.Tensor, z: torch.Tensor, length: torch.Tensor | None) -> torch.Tensor:
        """The decoder after FiLM: z' [B, D] or per frame [B, T, D] (modulated), z [B, D] (for
        latent reinforcement)."""
        first = z_mod[:, 0] if z_mod.dim() == 3 else z_mod
        return self.decode_from_state(z_mod, z, length, self.start_state(first))[0]

    def decode_carried(self, z: torch.Tensor, gamma: torch.Tensor, beta: torch.Tensor, length: torch.Tensor,
                       carried: torch.Tensor, weight: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Training (train.carried_state_rate): z, gamma, beta [B, D], the GRUs starting from
        weight * carried + (1 - weight) * start_state(z') (carried [layers, B, H], weight [B]) ->
        (motion [B, T, 147], the GRUs' final state [layers, B, H])."""
        z_mod = film(z, gamma, beta)
        start = self.start_state(z_mod)
        start = torch.zeros_like(carried) if start is None else start
        w = weight[None, :, None]
        return self.decode_from_state(z_mod, z, length, w * carried + (1 - w) * start)

    @property
    def state_shape(self) -> tuple[int, int]:
        """The GRUs' state as (layers, hidden): a state tensor is [layers, B, hidden]."""
        return len(self.grus), self.grus[0].hidden_size

    def start_state(self, z_mod: torch.Tensor) -> torch.Tensor | None:
        """z' [B, D] -> the GRUs' state a clip starts from, [layers, B, H] (None without
        decoder_initial_state: zeros)."""
        if self.initial_state is None:
            return None
        return torch.tanh(self.initial_state(z_mod)).reshape(z_mod.shape[0], len(self.grus), -1).transpose(0, 1)

    def decode_from_state(self, z_mod: torch.Tensor, z: torch.Tensor, length: torch.Tensor | None,
                          state: torch.Tensor | None) -> tuple[torch.Tensor, torch.Tensor]:
        """As decode_modulated, the GRUs starting from `state` [layers, B, H] (None: zeros) ->
        (motion [B, T, 147], each GRU's state after the last frame [layers, B, H])."""
        # Linear([z'; TE(t)]) written as two Linears so a constant z' is broadcast over T without a repeat
        te = self.time_encoding(z_mod.shape[1] if length is None else length)
        per_frame = lambda x: x if z_mod.dim() == 3 else x[:, None, :]  # noqa: E731
        z_in = per_frame(self.z_to_input(z_mod))  # first: the exported graph's node order (umcvae.export)
        h = z_in + self.time_to_input(te)[None, :, :]
        if self.input_mlp is not None:
            h = self.input_mlp(h)
        last = []
        for i, gru in enumerate(self.grus):
            x = self.norms[i](h) if self.residual else h
            if i > 0 and self.latent_reinforcement:
                x = x + z[:, None, :]
            y, h_n = gru(x, None if state is None else state[i:i + 1].contiguous())
            last.append(h_n)
            h = h + y if self.residual else y
        pose = self.to_pose(h)
        if self.to_turn is not None:  # each frame's turn bounded to +-MAX_TURN (unbounded, a run diverged at step 2,400)
            turn = MAX_TURN * torch.tanh(self.to_turn(h)[..., 0] / MAX_TURN)
            pose = turned(pose, turn.cumsum(1), self.root_xz)
        if self.root_steps:  # decoder_root "velocity" / "heading": X/Z are per-frame steps, summed into the position
            x, z_ = self.root_xz
            pose = torch.cat((pose[..., :x], pose[..., x:x + 1].cumsum(1), pose[..., x + 1:z_],
                              pose[..., z_:z_ + 1].cumsum(1), pose[..., z_ + 1:]), dim=-1)
        return pose, torch.cat(last, 0)


def periodic_harmonics(period: int) -> int:
    """How many harmonics of `period` frames the periodic time encoding uses: those no faster than the
    paper's fastest channel (a period of 2 pi frames); faster ones alternate nearly every frame, and a
    probe's decoder shook in the frames only the phase-blind loss scores (docs/experiments.md)."""
    return int(period / (2 * math.pi))  # >= 1: ModelConfig accepts periods of 8 frames or more


def turned(pose: torch.Tensor, heading: torch.Tensor, root_xz: tuple[int, int]) -> torch.Tensor:
    """decoder_root "heading": pose [B, T, 147] (the root's 6D rotation first, its X/Z steps at
    root_xz) and heading [B, T] (radians about +Y) -> the pose with the root's rotation and its steps
    turned by the heading (the rotation's two 6D columns and the step are vectors in world axes)."""
    c, s = torch.cos(heading)[..., None], torch.sin(heading)[..., None]

    def about_y(v: torch.Tensor) -> torch.Tensor:  # [..., 3] vectors
        return torch.cat((c * v[..., 0:1] + s * v[..., 2:3], v[..., 1:2], -s * v[..., 0:1] + c * v[..., 2:3]), -1)
    x, z = root_xz
    step = about_y(torch.cat((pose[..., x:x + 1], torch.zeros_like(pose[..., x:x + 1]), pose[..., z:z + 1]), -1))
    return torch.cat((about_y(pose[..., 0:3]), about_y(pose[..., 3:6]), pose[..., 6:x], step[..., 0:1],
                      pose[..., x + 1:z], step[..., 2:3], pose[..., z + 1:]), dim=-1)


def constant_schedule(film_rows: torch.Tensor, frames: int) -> torch.Tensor:
    """gamma or beta [B, D] -> the per-frame schedule [B, T, D] of one clip (the same row every frame)."""
    return film_rows[:, None, :].expand(-1, int(frames), -1).contiguous()


def length_tensor(frames: int) -> torch.Tensor:
    """The decoder's length input: int64 tensor of shape [1]."""
    return torch.tensor([int(frames)], dtype=torch.int64)
