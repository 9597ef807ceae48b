"""The whole CVAE (UMCVAE) used for training and inference, and its checkpoints."""
from __future__ import annotations

import torch
import torch.nn as nn
import torch.nn.functional as F

from umcvae.model.agnostic_encoder import ActionAgnosticEncoder
from umcvae.model.aware_encoder import ActionAwareEncoder, ActionBias, FiLMGenerator
from umcvae.model.config import ModelConfig
from umcvae.model.temporal_decoder import TemporalDecoder, length_tensor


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
        mu, logvar = self.part("action_agnostic_encoder")(x)
        if self.cfg.logvar_max is not None:  # soft: the gradient never vanishes above the bound
            logvar = self.cfg.logvar_max - F.softplus(self.cfg.logvar_max - logvar)
        return mu, logvar

    def modulation(self, motion: torch.Tensor | None, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """FiLM parameters gamma, beta [B, D] (motion is unused in the bias ablation)."""
        if self.cfg.uses_aawe:
            features = self.part("action_aware_encoder")(motion, action)
            return self.part("film_generator")(features)
        return self.action_bias(action)

    def part(self, name: str) -> nn.Module:
        """A sub-network; a clear error where a decoder-only release (an evaluation row) left it out."""
        module = getattr(self, name)
        if module is None:
            raise ValueError(f"this model was loaded from a decoder-only release (an evaluation row): it has no "
                             f"{name}; build banks and encode with the run's full release")
        return module

    def forward(self, motion: torch.Tensor, action: torch.Tensor, prior_z_rate: float = 0.0,
                carried: tuple[torch.Tensor, torch.Tensor] | None = None, prior_frames: int = 0,
                next_frames: int = 0) -> dict:
        """Training pass on windows motion [B, T, 147], action [B] -> dict with recon, mu, logvar, ...

        prior_z_rate (training only): the fraction of windows whose z is replaced by a fresh
        draw from the prior N(0, I), so the decoder is trained on the inference path itself
        (prior z + the window's FiLM parameters) and must read the action from FiLM.
        carried (training only): (state [layers, B, H], weight [B]): the GRUs start from
        weight * state + (1 - weight) * their start state (train.carried_state_rate); the dict then
        has "state", the GRUs' final state.
        prior_frames (training only, train.prior_decode_frames): motion is [B, prior_frames, 147],
        the window and the frames of its clip that follow; the encoders read the window
        (model.window_frames), the prior-z windows are decoded for all prior_frames from frame 0
        ("prior_recon" [prior rows, prior_frames, 147]) and "recon" holds every window's first
        window_frames.
        next_frames (training only, train.continuation_l2; with prior_frames): the other windows
        are decoded that many frames past their window too ("recon_next" [B, next_frames, 147], the
        prior-z rows' part of it unused).
        """
        length = self.cfg.window_frames if prior_frames else motion.shape[1]
        long = prior_frames if prior_frames > length else 0
        motion = motion[:, :length]
        mu, logvar = self.encode(motion, action)
        z = mu + torch.randn_like(mu) * torch.exp(0.5 * logvar) if self.training else mu
        from_prior = None
        if self.training and prior_z_rate > 0:
            from_prior = torch.rand(z.shape[0]) < prior_z_rate
            z = torch.where(from_prior[:, None], torch.randn_like(z), z)
        gamma, beta = self.modulation(motion, action)
        prior_recon = None
        if long and from_prior is not None and bool(from_prior.any()):
            rows = (~from_prior).nonzero()[:, 0], from_prior.nonzero()[:, 0]
            parts = [self.decode_rows(r, n, z, gamma, beta, carried)
                     for r, n in zip(rows, (length + next_frames, long))]
            recon = z.new_zeros(len(z), length + next_frames, parts[1][0].shape[2])
            recon[rows[0]], recon[rows[1]] = parts[0][0], parts[1][0][:, :length + next_frames]
            prior_recon = parts[1][0]
            state = None
            if carried is not None:
                state = parts[1][1].new_zeros(parts[1][1].shape[0], len(z), parts[1][1].shape[2])
                state[:, rows[0]], state[:, rows[1]] = parts[0][1], parts[1][1]
        else:
            recon, state = self.decode_rows(None, length + next_frames, z, gamma, beta, carried)
        recon, recon_next = recon[:, :length], recon[:, length:]
        return {"recon": recon, "recon_next": recon_next if next_frames else None, "mu": mu, "logvar": logvar,
                "z": z, "gamma": gamma, "beta": beta, "from_prior": from_prior, "state": state,
                "prior_recon": prior_recon}

    def decode_rows(self, rows, frames, z, gamma, beta, carried):
        """Training: decode the windows `rows` (None: all) for `frames` frames -> (motion, the GRUs'
        final state or None without a carried state)."""
        pick = (lambda x: x) if rows is None else (lambda x: None if x is None else x[rows])  # noqa: E731
        if carried is None:
            return self.decoder(pick(z), pick(gamma), pick(beta), length_tensor(frames)), None
        state, weight = carried
        state = state if rows is None else state[:, rows]
        return self.decoder.decode_carried(pick(z), pick(gamma), pick(beta), length_tensor(frames),
                                           state, pick(weight))

    @torch.no_grad()
    def generate(self, gamma: torch.Tensor, beta: torch.Tensor, frames: int,
                 generator: torch.Generator | None = None) -> torch.Tensor:
        """Paper 3.1 inference: z ~ N(0, I) modulated by bank entries gamma, beta [B, D] -> [B, T, 147]."""
        z = torch.randn(gamma.shape, generator=generator, dtype=gamma.dtype)
        return self.decoder(z, gamma, beta, length_tensor(frames))


def load_parts(model: UMCVAE, weights: dict, parts: list[str] | None) -> None:
    """Load every sub-network (parts None), or only `parts` (a decoder-only release,
    umcvae.train_utils.run_state.decoder_only): the others are set to None."""
    if parts is None:
        model.load_state_dict(weights)
        return
    missing, unexpected = model.load_state_dict(weights, strict=False)
    wrong = list(unexpected) + [k for k in missing if k.split(".")[0] in parts]
    if wrong:
        raise KeyError(f"a release of parts {parts} does not fit the model: {wrong[:3]}")
    for name in list(model._modules):
        if name not in parts:
            setattr(model, name, None)


def count_parameters(module: nn.Module) -> int:
    return sum(p.numel() for p in module.parameters())


# Fields added after checkpoints were committed, with the value those checkpoints were trained with.
_OLDER_CHECKPOINT_DEFAULTS = {"aawe_output_norm": False}
# Fields removed since (options no shipped or ablation model uses; docs/experiments.md): a checkpoint
# that has one at this value is read without it, any other value is a model this code cannot build.
_RETIRED_FIELDS = {"latent_time_modulation": False, "time_encoding": "sinusoid", "time_input": True}


def model_config_of(ckpt: dict) -> ModelConfig:
    """The ModelConfig a release or run checkpoint was trained with (older files lack newer fields)."""
    cfg_dict = dict(ckpt["config"]["model"] if "model" in ckpt["config"] else ckpt["config"])
    for key, value in _OLDER_CHECKPOINT_DEFAULTS.items():
        cfg_dict.setdefault(key, value)
    if "time_encoding" in cfg_dict:  # the retired pair (time_encoding, time_encoding_period): its period unused
        cfg_dict.pop("time_encoding_period", None)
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
        load_parts(model, ckpt["model"], ckpt.get("parts"))
    except (AttributeError, KeyError, TypeError, ValueError, RuntimeError) as e:
        raise CheckpointError(path, f"is not a UM-CVAE model checkpoint ({type(e).__name__}: {first_line(e)})") from e
    model.eval()
    return model, ckpt
