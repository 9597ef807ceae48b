"""The model's hyper-parameters (ModelConfig): every size and switch of the network, checked."""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from umcvae.skeleton import NUM_JOINTS, POSE_CHANNELS

MODULATIONS = ("film", "bias")
AAGE_READOUTS = ("first_step", "all_steps")
DECODER_INPUTS = ("linear", "mlp")
DECODER_ROOTS = ("position", "velocity", "heading")


@dataclass
class ModelConfig:
    """Every hyper-parameter of the network with its default (a config file's model block overrides
    some: export/configs/).

    Sizes that differ from the paper's are chosen for the 2-core CPU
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
    # Ours: the AAGE's log-variance is bounded from above, softly, at this value:
    # logvar_max - softplus(logvar_max - logvar) (None: the paper, no bound). 0 keeps every posterior
    # dimension no wider than the prior. Without it, at a KL weight of 1e-6 single dimensions rose to
    # logvar +10 after the autoencoder steps and one noisy z blew the pose loss up to 5.6 (recovered
    # within 10 steps; docs/experiments.md, "Bringing the full loss in").
    logvar_max: float | None = None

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
    # 0 (paper): the sinusoid's periods spread geometrically up to time_encoding_max_period, so past
    # the frames a decoder was trained on every frame's encoding is new to it. P (ours): harmonics of
    # P frames no faster than the paper's fastest channel (periods P, P/2, ... down to 2 pi frames,
    # repeated over the channels), so TE(t + P) = TE(t) and a decoder trained on P frames has met
    # every frame's encoding.
    time_encoding_period: int = 0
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
    # The root's horizontal position. "position" (paper): the decoder outputs it per frame, relative
    # to frame 0, so a motion can only go as far as the training windows went (a walk decoded for 700
    # frames stopped 7 m out, after frame 160: docs/experiments.md, "Any length"). "velocity" (ours):
    # the decoder outputs each frame's X/Z step and sums them (its output is still the position).
    # "heading" (ours): as "velocity", and the decoder also outputs the root's turn about the vertical
    # each frame, summed into a heading that turns the root's rotation and its steps, so that a turn
    # goes on from where it is instead of returning to the headings of the training windows (the
    # absolute root swung back about 25-60 degrees after frame 64: docs/experiments.md, "Any length").
    decoder_root: str = "position"

    def __post_init__(self):
        for name in ("aage_channels", "aage_kernels", "aawe_node_channels"):
            setattr(self, name, tuple(int(v) for v in getattr(self, name)))
        if self.modulation not in MODULATIONS:
            raise ValueError(f"model.modulation must be one of {MODULATIONS}, got {self.modulation!r}")
        if self.aage_readout not in AAGE_READOUTS:
            raise ValueError(f"model.aage_readout must be one of {AAGE_READOUTS}, got {self.aage_readout!r}")
        if self.decoder_input not in DECODER_INPUTS:
            raise ValueError(f"model.decoder_input must be one of {DECODER_INPUTS}, got {self.decoder_input!r}")
        if self.decoder_root not in DECODER_ROOTS:
            raise ValueError(f"model.decoder_root must be one of {DECODER_ROOTS}, got {self.decoder_root!r}")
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
        if self.time_encoding_period and (self.time_encoding_period < 8 or self.time_encoding_period % 2):
            raise ValueError(f"model.time_encoding_period must be 0 (the paper's sinusoid) or an even number of frames >= 8 "
                             f"(its harmonics are those no faster than 2 pi frames: a shorter period has none), "
                             f"got {self.time_encoding_period}")
        if self.latent_reinforcement and self.decoder_hidden != self.latent_dim:
            raise ValueError("latent reinforcement adds z to the GRU inputs: decoder_hidden must equal latent_dim")
        for name in ("gagcn_gating_dropout", "film_gamma_dropout"):
            if not 0.0 <= getattr(self, name) < 1.0:
                raise ValueError(f"model.{name} must be in [0, 1), got {getattr(self, name)}")
        if self.logvar_max is not None and not (isinstance(self.logvar_max, (int, float))
                                                and not isinstance(self.logvar_max, bool)
                                                and math.isfinite(self.logvar_max)):
            raise ValueError(f"model.logvar_max must be a finite number or null, got {self.logvar_max!r}")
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
