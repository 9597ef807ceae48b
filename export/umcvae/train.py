"""Train UM-CVAE (paper 3.2): L = l_pr * L_pr + l_vr * L_vr + l_kl * L_kl.

    python -m umcvae.train --config export/configs/bandai10.json [--name NAME] [--resume] [--minutes M]
    torchrun --nproc_per_node N -m umcvae.train --config ...      (DDP + DistributedSampler, gloo)
    python -m umcvae.train --release runs/bandai10 --out export/checkpoints/umcvae_bandai10.pt

Writes runs/<name>/: train.jsonl (one line of losses per log interval), checkpoint.pt (atomic,
every few minutes and at the end: model, optimizer, step, sampler position, every RNG state)
with config.json beside it, and final.json. `--resume` continues from checkpoint.pt and draws
the same next batch with the same noise, so the next-step loss equals the uninterrupted run's.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import random
import sys
import time
from dataclasses import dataclass, field

import numpy as np
import torch
import torch.distributed as dist
from tqdm import tqdm

from umcvae.cli import command
from umcvae.errors import InputError
from umcvae.io_utils import atomic_torch_save, atomic_write_json, load_checkpoint, sha256_file
from umcvae.model import GROWABLE_FIELDS, ModelConfig, UMCVAE, count_parameters, model_config_of

REPO_ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


@dataclass
class TrainConfig:
    """Every training hyper-parameter with its default (paths relative to the repo root)."""

    dataset: str = "data/bandai10.npz"
    dataset_name: str = "bandai10"
    body: str | None = "public/models/body.glb"  # null: no vertex loss
    seed: int = 0
    batch_size: int = 32
    mirror: bool = True  # random left/right mirroring of train windows (labels swapped)
    canonical_windows: bool = True  # each window re-based to start at the origin facing +Z
    max_steps: int = 7000  # the LR schedule's length when no time budget is given
    minutes: float | None = None  # wall-clock budget: the schedule is fitted to it (see plan_steps)
    calibration_steps: int = 20  # steps timed to turn `minutes` into a planned step count
    replan_every: int = 500  # with `minutes`: re-fit the planned steps to the recent step rate
    lr: float = 5e-4  # 1e-3 let the FiLM parameters drift far from the scale of z
    min_lr_ratio: float = 0.05  # cosine decay to lr * min_lr_ratio
    warmup_steps: int = 200
    weight_decay: float = 0.01
    grad_clip: float = 1.0
    lambda_pose: float = 1.0
    lambda_vertex: float = 1.0
    # KL summed over latent dims, mean over the batch, weighed as in ACTOR (method-notes).
    # 2e-4 was tried first: the posterior collapsed (KL ~19 nats) and the pose loss plateaued.
    lambda_kl: float = 1e-5
    # Fraction of windows decoded from a prior z instead of the encoder's (UMCVAE.forward). Without
    # it (session 1) the decoder read the action from z: 93% recognizer accuracy on reconstructions
    # but ~51% on generations from z ~ N(0, I) + a bank entry.
    prior_z_rate: float = 0.0
    # The loss of those windows: "l2" (pose and vertex L2 to the window, as the others) or
    # "spectrum" (train_utils.prior_loss: means and temporal spectrum magnitudes, blind to the
    # phase that a prior z cannot know; no vertex loss on them).
    prior_loss: str = "l2"
    # > 0: the other windows' pose loss compares temporal spectrum bins at or above this frequency
    # by magnitude only (train_utils.prior_loss.spectral_pose_loss): z fixes the phase of the slow
    # motion but not of a wave's oscillation, whose L2 optimum is no oscillation. 0: pose L2.
    phase_blind_hz: float = 0.0
    # Weight of the encoder's loss against an action classifier on mu (train_utils.adversary):
    # z is pushed to carry no action, so the decoder must take the action from FiLM. 0 = off.
    lambda_agnostic: float = 0.0
    vertex_subset: int = 384  # fixed vertices (farthest-point sampled on the rest body)
    vertex_frames: int = 8  # frames per window the vertex loss skins (random each step); 0 = all
    # "l2": vertex positions compared frame by frame. "spectrum": the vertex trajectories compared
    # as the pose loss is with phase_blind_hz (train_utils.prior_loss.spectral_pose_loss): the slow
    # bins exactly, the bins from phase_blind_hz up by magnitude, so a step or a swing of the right
    # size is not pulled toward the phase average. Needs consecutive frames (vertex_frames 0) and
    # phase_blind_hz > 0; pay for all frames with a smaller vertex_subset.
    vertex_loss: str = "l2"
    log_every: int = 10
    checkpoint_minutes: float = 3.0
    num_threads: int = 0  # 0: os.cpu_count() (shared among torchrun processes)
    fixed_windows: int = 0  # > 0: train on this many fixed windows (overfit tests)
    release_checkpoint: str | None = None  # weights-only checkpoint written at the end
    # Start from another run's checkpoint (weights and optimizer moments) with a fresh schedule:
    # a second phase (warm restart); steps and minutes of the phases add up in the release.
    init_from: str | None = None

    def __post_init__(self):
        for name in ("batch_size", "max_steps", "log_every", "calibration_steps", "replan_every"):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"train.{name} must be >= 1, got {getattr(self, name)}")
        for name in ("lr", "checkpoint_minutes"):
            if not getattr(self, name) > 0:
                raise ValueError(f"train.{name} must be > 0, got {getattr(self, name)}")
        for name in ("lambda_pose", "lambda_vertex", "lambda_kl", "lambda_agnostic", "weight_decay", "grad_clip",
                     "warmup_steps", "vertex_subset", "vertex_frames", "num_threads", "fixed_windows", "phase_blind_hz"):
            if getattr(self, name) < 0:
                raise ValueError(f"train.{name} must be >= 0, got {getattr(self, name)}")
        if not 0 <= self.prior_z_rate <= 1:
            raise ValueError(f"train.prior_z_rate must be in [0, 1], got {self.prior_z_rate}")
        if self.prior_loss not in ("l2", "spectrum"):
            raise ValueError(f"train.prior_loss must be \"l2\" or \"spectrum\", got {self.prior_loss!r}")
        if self.vertex_loss not in ("l2", "spectrum"):
            raise ValueError(f"train.vertex_loss must be \"l2\" or \"spectrum\", got {self.vertex_loss!r}")
        if self.vertex_loss == "spectrum" and (self.vertex_frames != 0 or not self.phase_blind_hz > 0):
            raise ValueError("train.vertex_loss \"spectrum\" compares whole trajectories: it needs "
                             f"train.vertex_frames 0 (got {self.vertex_frames}) and train.phase_blind_hz > 0 "
                             f"(got {self.phase_blind_hz})")
        if not 0 <= self.min_lr_ratio <= 1:
            raise ValueError(f"train.min_lr_ratio must be in [0, 1], got {self.min_lr_ratio}")
        if self.minutes is not None and not self.minutes > 0:
            raise ValueError(f"train.minutes must be > 0 or null, got {self.minutes}")


@dataclass
class Config:
    name: str = "run"
    model: ModelConfig = field(default_factory=ModelConfig)
    train: TrainConfig = field(default_factory=TrainConfig)

    def to_dict(self) -> dict:
        return {"name": self.name, "model": self.model.to_dict(), "train": dataclasses.asdict(self.train)}

    @classmethod
    def from_dict(cls, d: dict) -> "Config":
        unknown = sorted(set(d) - {"name", "model", "train", "comment"})
        if unknown:
            raise ValueError(f"unknown config key(s) {unknown}; allowed top-level keys: name, model, train, comment")
        train = dict(d.get("train", {}))
        t_known = {f.name for f in dataclasses.fields(TrainConfig)}
        bad = sorted(set(train) - t_known)
        if bad:
            raise ValueError(f"unknown train config key(s) {bad}; known keys: {sorted(t_known)}")
        return cls(name=d.get("name", "run"), model=ModelConfig.from_dict(dict(d.get("model", {}))),
                   train=TrainConfig(**train))


def load_config(path: str) -> Config:
    with open(path) as f:
        try:
            d = json.load(f)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not valid JSON ({e})") from None
    try:
        return Config.from_dict(d)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{path}: {e}") from None


def repo_path(p: str) -> str:
    return p if os.path.isabs(p) else os.path.join(REPO_ROOT, p)


# --------------------------------------------------------------------------------------------
# Losses and schedule
# --------------------------------------------------------------------------------------------
def kl_divergence(mu: torch.Tensor, logvar: torch.Tensor) -> torch.Tensor:
    """KL(q(z|X) || N(0, I)) summed over latent dims, mean over the batch."""
    return (-0.5 * (1 + logvar - mu.pow(2) - logvar.exp()).sum(dim=1)).mean()


def compute_losses(out: dict, motion: torch.Tensor, tc: TrainConfig, vertex_body=None) -> dict:
    """Pose L2 on the 147 channels, vertex L2 through the body's skinning, KL; mean squared errors
    as in ACTOR (the paper's 1/T sum of norms, squared and averaged over channels). With
    tc.prior_loss "spectrum", the windows decoded from a prior z (out["from_prior"]) get
    train_utils.prior_loss instead of pose and vertex L2 ("prior_spectrum")."""
    recon = out["recon"]
    if tc.phase_blind_hz > 0:
        from umcvae.skeleton import DEFAULT_FPS
        from umcvae.train_utils.prior_loss import phase_bins_for, spectral_pose_loss
        bins = phase_bins_for(tc.phase_blind_hz, motion.shape[1], DEFAULT_FPS)
        row_pose = lambda r, m: spectral_pose_loss(r, m, bins)  # noqa: E731
    else:
        row_pose = lambda r, m: ((r - m) ** 2).mean((1, 2))  # noqa: E731
    keep = None  # rows under the pose loss and vertex L2 (None: all)
    if tc.prior_loss == "spectrum" and out.get("from_prior") is not None and bool(out["from_prior"].any()):
        from umcvae.train_utils.prior_loss import shift_invariant_loss
        prior = out["from_prior"]
        keep = ~prior
        spectrum = shift_invariant_loss(recon[prior], motion[prior]).sum() / len(prior)
    if keep is None:
        pose = row_pose(recon, motion).mean()
    else:
        pose = row_pose(recon[keep], motion[keep]).sum() / len(keep)
        recon, motion = recon[keep], motion[keep]
    losses = {"pose": pose, "kl": kl_divergence(out["mu"], out["logvar"])}
    total = tc.lambda_pose * losses["pose"] + tc.lambda_kl * losses["kl"]
    if keep is not None:
        losses["prior_spectrum"] = spectrum
        total = total + tc.lambda_pose * spectrum
    if vertex_body is not None and tc.lambda_vertex > 0 and len(motion):
        if 0 < tc.vertex_frames < motion.shape[1]:
            # Skinning every frame costs more than the rest of the step on 2 cores (measured
            # 0.66 s of LBS for 32 x 64 frames); a random subset of frames per window is an
            # unbiased estimate of the same mean at 1/8 of the cost.
            frames = torch.rand(motion.shape[:2]).argsort(dim=1)[:, : tc.vertex_frames]
            pick = lambda x: torch.gather(x, 1, frames[..., None].expand(-1, -1, x.shape[-1]))  # noqa: E731
            motion, recon = pick(motion), pick(recon)
        with torch.no_grad():
            target = vertex_body(motion)
        if tc.vertex_loss == "spectrum":  # [B, T, V', 3] -> [B, T, 3V'] trajectories
            losses["vertex"] = row_pose(vertex_body(recon).flatten(2), target.flatten(2)).mean()
        else:
            losses["vertex"] = torch.mean((vertex_body(recon) - target) ** 2)
        if keep is not None:
            losses["vertex"] = losses["vertex"] * len(motion) / len(keep)
        total = total + tc.lambda_vertex * losses["vertex"]
    losses["total"] = total
    return losses


def learning_rate(step: int, planned_steps: int, tc: TrainConfig) -> float:
    """Linear warm-up, then cosine decay to lr * min_lr_ratio at planned_steps."""
    if step < tc.warmup_steps:
        return tc.lr * (step + 1) / tc.warmup_steps
    progress = min(1.0, (step - tc.warmup_steps) / max(1, planned_steps - tc.warmup_steps))
    return tc.lr * (tc.min_lr_ratio + (1 - tc.min_lr_ratio) * 0.5 * (1 + math.cos(math.pi * progress)))


def plan_steps(tc: TrainConfig, seconds_per_step: float | None, step: int = 0, elapsed_s: float = 0.0) -> int:
    """The step count the schedule runs over: max_steps, or what `minutes` buys if fewer
    (the steps done so far plus the rest of the budget at the measured rate)."""
    if tc.minutes is None or seconds_per_step is None:
        return tc.max_steps
    more = int(max(0.0, tc.minutes * 60 - elapsed_s) / seconds_per_step)
    return max(step + 1, min(tc.max_steps, step + more))


# --------------------------------------------------------------------------------------------
# RNG and checkpoints
# --------------------------------------------------------------------------------------------
def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed % 2**32)
    torch.manual_seed(seed)


def rng_state() -> dict:
    """Tensors and plain containers only (a weights-only load reads them): numpy's key array as a list."""
    kind, keys, pos, has_gauss, gauss = np.random.get_state()
    return {"torch": torch.get_rng_state(), "numpy": (kind, keys.tolist(), int(pos), int(has_gauss), float(gauss)),
            "python": random.getstate()}


def set_rng_state(s: dict) -> None:
    torch.set_rng_state(s["torch"])
    np.random.set_state(tuple(s["numpy"]))  # older run checkpoints hold np.random.get_state() itself
    random.setstate(s["python"])


def release_dict(state: dict) -> dict:
    """Weights only: what export, evaluation and the bank need (steps and minutes of all phases)."""
    phases = state.get("phases", []) + [{"name": state["config"]["name"], "steps": state["step"],
                                         "minutes": round(state["elapsed_s"] / 60, 2)}]
    return {"config": state["config"], "model": state["model"], "steps": sum(p["steps"] for p in phases),
            "train_minutes": round(sum(p["minutes"] for p in phases), 2), "phases": phases,
            "final_losses": state.get("last_losses"),
            "dataset": state["config"]["train"]["dataset_name"], "fps": state.get("fps", 20),
            "action_names": state.get("action_names"), "style_names": state.get("style_names"),
            "dataset_sha256": state.get("dataset_sha256"), "train_clips": state.get("train_clips")}


def write_release(run_dir: str, out: str) -> dict:
    state = load_checkpoint(os.path.join(run_dir, "checkpoint.pt"), "a training run checkpoint (--release RUN_DIR)",
                            keys=("config", "model", "step", "elapsed_s"))
    rel = release_dict(state)
    atomic_torch_save(rel, out)
    return rel


# --------------------------------------------------------------------------------------------
# Training loop
# --------------------------------------------------------------------------------------------
class Trainer:
    def __init__(self, cfg: Config, run_dir: str, resume: bool = False, quiet: bool = False):
        from umcvae.train_utils.data import VertexLossBody, load_body, load_clips
        from umcvae.train_utils.windows import WindowBatches

        self.cfg, self.run_dir, self.quiet = cfg, run_dir, quiet
        tc = cfg.train
        self.distributed = int(os.environ.get("WORLD_SIZE", "1")) > 1
        if self.distributed and not dist.is_initialized():
            dist.init_process_group("gloo")
        self.rank = dist.get_rank() if self.distributed else 0
        self.world = dist.get_world_size() if self.distributed else 1
        threads = tc.num_threads or os.cpu_count() or 1
        torch.set_num_threads(max(1, threads // self.world))
        seed_everything(tc.seed + self.rank)

        self.clips = load_clips(repo_path(tc.dataset), "train", mirror=tc.mirror)
        self.dataset_sha256 = sha256_file(repo_path(tc.dataset)) if self.rank == 0 else None
        if len(self.clips.action_names) != cfg.model.num_actions:
            raise ValueError(f"model.num_actions = {cfg.model.num_actions} but the dataset has "
                             f"{len(self.clips.action_names)} actions")
        self.batches = WindowBatches(self.clips, cfg.model.window_frames, tc.batch_size, tc.seed,
                                     mirror=tc.mirror, canonical=tc.canonical_windows,
                                     num_replicas=self.world, rank=self.rank, fixed_windows=tc.fixed_windows)
        self.vertex_body = None
        if tc.body and tc.lambda_vertex > 0:
            self.vertex_body = VertexLossBody(load_body(repo_path(tc.body)), tc.vertex_subset, tc.seed)
            self.vertex_body.requires_grad_(False)

        torch.manual_seed(tc.seed)  # same initial weights on every rank
        self.model = UMCVAE(cfg.model)
        self.net = self.model
        if self.distributed:
            self.net = torch.nn.parallel.DistributedDataParallel(self.model)
        self.optimizer = torch.optim.AdamW(self.model.parameters(), lr=tc.lr, weight_decay=tc.weight_decay)
        self.adversary, self.adversary_optimizer = None, None
        if tc.lambda_agnostic > 0:
            from umcvae.train_utils.adversary import LatentActionAdversary
            self.adversary = LatentActionAdversary(cfg.model.latent_dim, cfg.model.num_actions)
            self.adversary_optimizer = torch.optim.AdamW(self.adversary.parameters(), lr=tc.lr)
        self.step, self.epoch, self.batch_index = 0, 0, 0
        self.elapsed_s, self.planned_steps, self.seconds_per_step = 0.0, None, None
        self.last_losses = None
        self.phases = []  # earlier phases (init_from): [{name, steps, minutes}]
        if tc.init_from and not resume:
            init = load_checkpoint(repo_path(tc.init_from), "a UM-CVAE checkpoint to start from (train.init_from)")
            grown = self._load_init_weights(init, tc.init_from)
            if "optimizer" in init and not grown:
                self.optimizer.load_state_dict(init["optimizer"])
            if "step" in init:  # a run checkpoint
                self.phases = init.get("phases", []) + [{"name": init["config"]["name"], "steps": init["step"],
                                                         "minutes": round(init["elapsed_s"] / 60, 2)}]
            else:  # a release checkpoint
                self.phases = init.get("phases") or [{"name": init["config"]["name"], "steps": init["steps"],
                                                      "minutes": init["train_minutes"]}]
        if resume:
            self._load(os.path.join(run_dir, "checkpoint.pt"))
        elif self.rank == 0:
            os.makedirs(run_dir, exist_ok=True)
            for f in ("train.jsonl", "final.json"):
                if os.path.exists(os.path.join(run_dir, f)):
                    os.remove(os.path.join(run_dir, f))

    # -- state ---------------------------------------------------------------------------------
    def _load_init_weights(self, init: dict, path: str) -> bool:
        """train.init_from: load a checkpoint's weights; True when the model grew (model.GROWABLE_FIELDS
        switched on here and off there: the new modules keep their identity initialisation)."""
        theirs, ours = model_config_of(init).to_dict(), self.cfg.model.to_dict()
        differ = sorted(k for k in ours if theirs[k] != ours[k])
        if any(k not in GROWABLE_FIELDS or theirs[k] or not ours[k] for k in differ):
            raise ValueError(f"train.init_from: {path} has another model config (differs in {differ}; "
                             f"only {list(GROWABLE_FIELDS)} may be switched on when starting from it)")
        result = self.model.load_state_dict(init["model"], strict=not differ)
        if result.unexpected_keys:
            raise ValueError(f"train.init_from: {path} has weights this model lacks: {result.unexpected_keys[:5]}")
        return bool(differ)

    def state(self) -> dict:
        return {"config": self.cfg.to_dict(), "model": self.model.state_dict(),
                "optimizer": self.optimizer.state_dict(), "step": self.step, "epoch": self.epoch,
                "batch_index": self.batch_index, "elapsed_s": self.elapsed_s,
                "planned_steps": self.planned_steps, "seconds_per_step": self.seconds_per_step,
                "rng": rng_state(), "last_losses": self.last_losses, "fps": 20,
                "dataset_sha256": self.dataset_sha256, "train_clips": len(self.clips), "phases": self.phases,
                "action_names": self.clips.action_names, "style_names": self.clips.style_names,
                **({"adversary": self.adversary.state_dict(), "adversary_optimizer": self.adversary_optimizer.state_dict()}
                   if self.adversary is not None else {})}

    def _load(self, path: str) -> None:
        s = load_checkpoint(path, "a training run checkpoint (--resume continues runs/<name>/checkpoint.pt)",
                            keys=("config", "model", "optimizer", "step", "epoch", "batch_index", "rng"))
        if model_config_of(s).to_dict() != self.cfg.model.to_dict():
            raise InputError(path, "was trained with another model config than --config gives (--resume needs the same)")
        self.model.load_state_dict(s["model"])
        self.optimizer.load_state_dict(s["optimizer"])
        self.step, self.epoch, self.batch_index = s["step"], s["epoch"], s["batch_index"]
        self.elapsed_s, self.planned_steps = s["elapsed_s"], s["planned_steps"]
        self.seconds_per_step, self.last_losses = s["seconds_per_step"], s["last_losses"]
        self.phases = s.get("phases", [])
        if self.adversary is not None:
            if "adversary" not in s:
                raise ValueError(f"--resume: {path} was trained without lambda_agnostic")
            self.adversary.load_state_dict(s["adversary"])
            self.adversary_optimizer.load_state_dict(s["adversary_optimizer"])
        if self.world == 1:
            set_rng_state(s["rng"])
        else:  # each rank's own noise stream, deterministic from the step
            seed_everything(self.cfg.train.seed + 7919 * self.rank + self.step)

    def save(self) -> None:
        if self.rank != 0:
            return
        atomic_write_json(os.path.join(self.run_dir, "config.json"), self.cfg.to_dict())
        atomic_torch_save(self.state(), os.path.join(self.run_dir, "checkpoint.pt"))

    def log(self, record: dict) -> None:
        if self.rank != 0:
            return
        with open(os.path.join(self.run_dir, "train.jsonl"), "a") as f:
            f.write(json.dumps(record) + "\n")

    # -- one step ------------------------------------------------------------------------------
    def next_batch(self):
        if self.batch_index >= self.batches.batches_per_epoch:
            self.epoch, self.batch_index = self.epoch + 1, 0
        motion, action, _ = self.batches.batch(self.epoch, self.batch_index)
        self.batch_index += 1
        return motion, action

    def train_step(self) -> dict:
        tc = self.cfg.train
        self.net.train()
        motion, action = self.next_batch()
        lr = learning_rate(self.step, self.planned_steps or tc.max_steps, tc)
        optimizers = [o for o in (self.optimizer, self.adversary_optimizer) if o is not None]
        for o in optimizers:
            for g in o.param_groups:
                g["lr"] = lr
        out = self.net(motion, action, tc.prior_z_rate)
        losses = compute_losses(out, motion, tc, self.vertex_body)
        backward = losses["total"]
        if self.adversary is not None:
            adv = self.adversary.losses(out["mu"], action)
            backward = backward + tc.lambda_agnostic * adv["agnostic"] + adv["adversary"]
            losses.update(adv)
        for o in optimizers:
            o.zero_grad(set_to_none=True)
        backward.backward()
        if tc.grad_clip > 0:
            torch.nn.utils.clip_grad_norm_(self.model.parameters(), tc.grad_clip)
        for o in optimizers:
            o.step()
        self.step += 1
        rec = {k: float(v.detach()) for k, v in losses.items()}
        rec["lr"] = lr
        return rec

    # -- the loop ------------------------------------------------------------------------------
    def fit(self, max_wall_s: float | None = None, stop_at_step: int | None = None,
            stop_below_pose: float | None = None) -> dict:
        """Train to the planned step count or the time budget; max_wall_s / stop_at_step /
        stop_below_pose end this session early (tests: a simulated kill, an overfit target)."""
        tc = self.cfg.train
        if self.planned_steps is None and tc.minutes is None:
            self.planned_steps = tc.max_steps
        t_start = time.perf_counter()
        last_ckpt = t_start
        t_last = t_start
        session_start_elapsed = self.elapsed_s
        bar = tqdm(total=self.planned_steps or tc.max_steps, initial=self.step, disable=self.quiet or self.rank != 0,
                   mininterval=1.0 if sys.stderr.isatty() else 15.0, dynamic_ncols=True, desc=self.cfg.name)
        acc, n_acc = {}, 0
        calib_t0, calib_step0 = 0.0, 0
        replan_t0, replan_step0 = self.elapsed_s, self.step
        while True:
            target = self.planned_steps or tc.max_steps
            if self.step >= target:
                break
            if tc.minutes is not None and self.elapsed_s >= tc.minutes * 60:
                break
            if max_wall_s is not None and time.perf_counter() - t_start >= max_wall_s:
                break
            if stop_at_step is not None and self.step >= stop_at_step:
                break
            rec = self.train_step()
            now = time.perf_counter()
            self.elapsed_s = session_start_elapsed + (now - t_start)
            if self.planned_steps is None:
                # time the steps after a short warm-up (the first ones are slow: allocation,
                # page faults), then plan what the rest of the budget buys at that rate
                if self.step == min(10, tc.calibration_steps // 2):
                    calib_t0, calib_step0 = self.elapsed_s, self.step
                elif self.step >= tc.calibration_steps:
                    self.seconds_per_step = (self.elapsed_s - calib_t0) / (self.step - calib_step0)
                    self.planned_steps = plan_steps(tc, self.seconds_per_step, self.step, self.elapsed_s)
                    bar.total = self.planned_steps
                    replan_t0, replan_step0 = self.elapsed_s, self.step
            elif tc.minutes is not None and self.step - replan_step0 >= tc.replan_every:
                # the machine is shared: re-fit the schedule's length to the recent rate
                self.seconds_per_step = (self.elapsed_s - replan_t0) / (self.step - replan_step0)
                self.planned_steps = plan_steps(tc, self.seconds_per_step, self.step, self.elapsed_s)
                bar.total = self.planned_steps
                replan_t0, replan_step0 = self.elapsed_s, self.step
            if stop_below_pose is not None and rec["pose"] <= stop_below_pose:
                self.last_losses, acc, n_acc = rec, {}, 0
                break
            for k, v in rec.items():
                acc[k] = acc.get(k, 0.0) + v
            n_acc += 1
            bar.update(1)
            if self.step % tc.log_every == 0 or self.step == (self.planned_steps or tc.max_steps):
                mean = {k: v / n_acc for k, v in acc.items()}
                self.last_losses = {k: round(v, 6) for k, v in mean.items()}
                self.log({"step": self.step, "epoch": self.epoch, "elapsed_s": round(self.elapsed_s, 1),
                          "s_per_step": round((now - t_last) / n_acc, 4), **self.last_losses})
                bar.set_postfix({k: f"{mean[k]:.4g}" for k in ("total", "pose", "vertex", "kl") if k in mean})
                acc, n_acc, t_last = {}, 0, now
            if now - last_ckpt >= tc.checkpoint_minutes * 60:
                self.save()
                last_ckpt = now
        bar.close()
        if n_acc:
            self.last_losses = {k: round(v / n_acc, 6) for k, v in acc.items()}
        self.save()
        summary = {"name": self.cfg.name, "steps": self.step, "planned_steps": self.planned_steps,
                   "train_minutes": round(self.elapsed_s / 60, 2), "final_losses": self.last_losses,
                   "parameters": count_parameters(self.model), "world_size": self.world}
        if self.rank == 0:
            atomic_write_json(os.path.join(self.run_dir, "final.json"), summary)
            done = self.step >= (self.planned_steps or tc.max_steps) or (
                tc.minutes is not None and self.elapsed_s >= tc.minutes * 60)
            if tc.release_checkpoint and done:
                atomic_torch_save(release_dict(self.state()), repo_path(tc.release_checkpoint))
        return summary


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--config", help="JSON config (export/configs/*.json)")
    p.add_argument("--name", help="run name: runs/<name>/ (default: the config's name)")
    p.add_argument("--resume", action="store_true", help="continue runs/<name>/checkpoint.pt")
    p.add_argument("--minutes", type=float, help="wall-clock budget (overrides train.minutes)")
    p.add_argument("--runs", default=os.path.join(REPO_ROOT, "runs"), help="folder of runs")
    p.add_argument("--release", metavar="RUN_DIR", help="write a weights-only checkpoint of RUN_DIR")
    p.add_argument("--out", help="with --release: output .pt path")
    args = p.parse_args(argv)
    if args.release:
        if not args.out:
            p.error("--release needs --out")
        rel = write_release(args.release, args.out)
        print(json.dumps({k: rel[k] for k in ("steps", "train_minutes", "final_losses", "dataset")}))
        return 0
    if not args.config:
        p.error("--config is required")
    cfg = load_config(args.config)
    if args.name:
        cfg.name = args.name
    if args.minutes is not None:
        cfg.train = dataclasses.replace(cfg.train, minutes=args.minutes)
    trainer = Trainer(cfg, os.path.join(args.runs, cfg.name), resume=args.resume)
    summary = trainer.fit()
    if trainer.rank == 0:
        print(json.dumps(summary))
    if trainer.distributed:
        dist.destroy_process_group()
    return 0


if __name__ == "__main__":
    sys.exit(main())
