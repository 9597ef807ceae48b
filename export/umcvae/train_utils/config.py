"""The training config: every hyper-parameter of a run (TrainConfig) and the file that holds it
with the model's (Config, load_config); paths in it are relative to the repository root."""
from __future__ import annotations

import dataclasses
import json
import os
from dataclasses import dataclass, field

from umcvae.model import ModelConfig

REPO_ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


@dataclass
class TrainConfig:
    """Every training hyper-parameter with its default (paths relative to the repo root)."""

    # The prepared dataset (python -m umcvae.data.prepare): every config names it; null only where
    # no data is read (unit tests of the losses). Its name (the manifest's data.name): the file's
    # name without .npz unless given.
    dataset: str | None = None
    dataset_name: str | None = None
    body: str | None = "public/models/body.glb"  # null: no vertex loss
    seed: int = 0
    batch_size: int = 32
    mirror: bool = True  # random left/right mirroring of train windows (labels swapped)
    # {action name: n}: each clip of that action appears n times in an epoch's permutation (others
    # once). The waves, 21% of the training clips, are learnt long after the steps are
    # (docs/experiments.md): repeating them gives the decoder their swings sooner. {}: off.
    action_repeats: dict = field(default_factory=dict)
    canonical_windows: bool = True  # each window re-based to start at the origin facing +Z
    max_steps: int = 7000  # the LR schedule's length when no time budget is given
    minutes: float | None = None  # wall-clock budget: the schedule is fitted to it (see plan_steps)
    calibration_steps: int = 20  # steps timed to turn `minutes` into a planned step count
    replan_every: int = 500  # with `minutes`: re-fit the planned steps to the recent step rate
    lr: float = 5e-4  # 1e-3 let the FiLM parameters drift far from the scale of z
    min_lr_ratio: float = 0.05  # cosine decay to lr * min_lr_ratio
    warmup_steps: int = 200
    # The LR stays at `lr` for the first N steps (after the warm-up), then decays (cosine) over the
    # rest: a plain-autoencoder phase at a constant LR learns the waves by ~3,000 steps, under a
    # cosine already decaying it did not (docs/experiments.md). 0: decay from the warm-up's end.
    lr_hold_steps: int = 0
    # Ours: the LR the decay starts from after the hold (null: lr). At the switch from the plain
    # autoencoder to the full loss, the summed-root decoder at 1e-3 lost every reconstruction within
    # 130 steps and its waves for good; at 3e-4 it kept them (docs/experiments.md, "Any length").
    lr_after_hold: float | None = None
    weight_decay: float = 0.01
    grad_clip: float = 1.0
    lambda_pose: float = 1.0
    lambda_vertex: float = 1.0
    # Weight of an L2 on the frame-to-frame change of the 147 channels (the windows under the pose
    # loss): the pose L2 weighs each temporal frequency by its power, so a wave's small fast swing
    # counts little next to the held pose; the change weighs it by about its frequency squared.
    lambda_velocity: float = 0.0
    # KL summed over latent dims, mean over the batch, weighed as in ACTOR.
    # 2e-4 was tried first: the posterior collapsed (KL ~19 nats) and the pose loss plateaued.
    lambda_kl: float = 1e-5
    # Fraction of windows decoded from a prior z instead of the encoder's (UMCVAE.forward). Without
    # it the decoder read the action from z: 93% recognizer accuracy on reconstructions
    # but ~51% on generations from z ~ N(0, I) + a bank entry.
    prior_z_rate: float = 0.0
    # The loss of those windows: "l2" (pose and vertex L2 to the window, as the others) or
    # "spectrum" (train_utils.prior_loss: means and temporal spectrum magnitudes, blind to the
    # phase that a prior z cannot know; no vertex loss on them).
    prior_loss: str = "l2"
    # Ours, for length: a window may start up to N frames before its clip's first frame and end up
    # to N frames after its last, the frames outside the clip padding without loss
    # (train_utils.windows.WindowBatches), so that no phase of the time encoding comes with a clip's ends: on
    # windows drawn where they fit, a clip's first and last frames fall at the window's first and
    # last. 0 (paper): windows where they fit in their clip. Less than model.window_frames.
    window_overhang: int = 0
    # Ours, for length: the prior-z windows are decoded for N frames from frame 0 (their window
    # and the frames of its clip that follow it), each 64 frames scored by the prior-z loss against
    # the clip's own (nothing past the clip's end), so that the decoder is trained on the path the
    # page runs past frame 64: its own state and clock, never a fresh start at a later clock.
    # 0 (paper): the window's own frames. A multiple of model.window_frames.
    prior_decode_frames: int = 0
    # Ours, for length: the windows of those long decodes that the prior-z loss scores start every N
    # frames. 0: back to back (frames 0-64, 64-128, ...), so that no scored window holds frames 63
    # and 64 together, and the phase-blind loss cannot see a jump between them. N < 64 (e.g. 32) adds
    # windows across each 64th frame.
    prior_score_stride: int = 0
    # Ours, for length: those windows' loss also compares the spectrum of the frame-to-frame change
    # (weight lambda_velocity), where a jump between two frames stands out. False: the pose only.
    prior_velocity: bool = False
    # Ours, for length: the encoder-z windows are decoded N frames past their window, and those
    # frames get the pose L2 against the frames of the clip that follow (where it goes on; none past
    # its end), so that a decoder that begins again after frame 64 pays for it in full, as the
    # phase-blind loss of the long prior-z decodes does not. 0 (paper): the window's own frames. At
    # most prior_decode_frames - window_frames (the frames of the clip a batch holds).
    continuation_l2: int = 0
    # Ours: the step from which continuation_l2 is on (0: from the first step, through the
    # plain-autoencoder phase; e.g. autoencoder_steps: with the full loss only).
    continuation_from: int = 0
    # Ours, for sequences: after the plain-autoencoder steps, this fraction of each batch's windows
    # start their GRUs from w * (the final state of another window of the previous batch, detached)
    # + (1 - w) * their own start state, w ~ U(0, 1), and must still reconstruct the window: a
    # decoder that recovers from a carried state holds a sequence's later segments (probe, fine-tune
    # of the shipped model: 67.7% -> 88.0% per segment in one pass, seam jerk +30%;
    # docs/experiments.md, "Why do a sequence's later segments lose their action?"). 0: off.
    carried_state_rate: float = 0.0
    # The first N steps train a plain autoencoder: pose L2 only (no KL, vertex loss, prior-z windows
    # or adversary), in which the decoder learns to read the steps' phase from z (the KL term from
    # step 0 keeps it from ever doing so; docs/experiments.md). The full loss from step N on. 0: off.
    autoencoder_steps: int = 0
    # Weight of the encoder's loss against an action classifier on mu (train_utils.adversary):
    # z is pushed to carry no action, so the decoder must take the action from FiLM. 0 = off.
    lambda_agnostic: float = 0.0
    vertex_subset: int = 384  # fixed vertices (farthest-point sampled on the rest body)
    vertex_frames: int = 8  # frames per window the vertex loss skins (random each step); 0 = all
    log_every: int = 10
    checkpoint_minutes: float = 3.0
    num_threads: int = 0  # 0: umcvae.cores.usable_cores() (shared among torchrun processes)
    fixed_windows: int = 0  # > 0: train on this many fixed windows (overfit tests)
    release_checkpoint: str | None = None  # weights-only checkpoint written at the end

    def __post_init__(self):
        if self.dataset_name is None and self.dataset:
            self.dataset_name = os.path.splitext(os.path.basename(self.dataset))[0]
        for name in ("batch_size", "max_steps", "log_every", "calibration_steps", "replan_every"):
            if int(getattr(self, name)) < 1:
                raise ValueError(f"train.{name} must be >= 1, got {getattr(self, name)}")
        if self.lr_after_hold is not None and not self.lr_after_hold > 0:
            raise ValueError(f"train.lr_after_hold must be > 0 or null, got {self.lr_after_hold}")
        for name in ("lr", "checkpoint_minutes"):
            if not getattr(self, name) > 0:
                raise ValueError(f"train.{name} must be > 0, got {getattr(self, name)}")
        for name in ("lambda_pose", "lambda_vertex", "lambda_velocity", "lambda_kl", "lambda_agnostic", "weight_decay", "grad_clip",
                     "warmup_steps", "lr_hold_steps", "autoencoder_steps", "prior_decode_frames", "prior_score_stride", "window_overhang", "continuation_l2", "continuation_from", "vertex_subset", "vertex_frames", "num_threads", "fixed_windows"):
            if getattr(self, name) < 0:
                raise ValueError(f"train.{name} must be >= 0, got {getattr(self, name)}")
        for name in ("prior_z_rate", "carried_state_rate"):
            if not 0 <= getattr(self, name) <= 1:
                raise ValueError(f"train.{name} must be in [0, 1], got {getattr(self, name)}")
        if self.prior_loss not in ("l2", "spectrum"):
            raise ValueError(f"train.prior_loss must be \"l2\" or \"spectrum\", got {self.prior_loss!r}")
        if not 0 <= self.min_lr_ratio <= 1:
            raise ValueError(f"train.min_lr_ratio must be in [0, 1], got {self.min_lr_ratio}")
        if not isinstance(self.action_repeats, dict) or not all(
                isinstance(k, str) and isinstance(v, int) and not isinstance(v, bool) and v >= 1
                for k, v in self.action_repeats.items()):
            raise ValueError(f"train.action_repeats must map action names to whole numbers >= 1, got {self.action_repeats!r}")
        if self.minutes is not None and not self.minutes > 0:
            raise ValueError(f"train.minutes must be > 0 or null, got {self.minutes}")
        if (self.prior_score_stride or self.prior_velocity) and not self.prior_decode_frames:
            raise ValueError("train.prior_score_stride and train.prior_velocity score the long prior-z decodes: "
                             "they need train.prior_decode_frames > 0")
        if self.prior_velocity and not self.lambda_velocity > 0:
            raise ValueError("train.prior_velocity weighs the frame-to-frame change by train.lambda_velocity, which is 0")


_TYPE_WORDS = {"int": "a whole number", "float": "a number", "bool": "true or false", "str": "a string",
               "dict": "an object", "tuple": "a list", "list": "a list"}


def _fits(value, word: str) -> bool:
    if word == "None":
        return value is None
    if word == "int":
        return isinstance(value, int) and not isinstance(value, bool)
    if word == "float":
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if word == "bool":
        return isinstance(value, bool)
    if word == "str":
        return isinstance(value, str)
    if word == "dict":
        return isinstance(value, dict)
    if word in ("tuple", "list"):
        return isinstance(value, (list, tuple))
    return True  # a type these configs do not use: left to the dataclass


def check_types(cls, values: dict, block: str) -> None:
    """ValueError naming `block.key`, the value and the expected type for the first value in
    `values` (a config file's block) that does not have its field's type in dataclass `cls`:
    "5" for a whole number, "no" for true/false, 5.7 for a step count are refused, not coerced."""
    for f in dataclasses.fields(cls):
        if f.name not in values:
            continue
        words = [w.strip() for w in str(f.type).split("|")]
        value = values[f.name]
        if not any(_fits(value, w) for w in words):
            expected = " or ".join(_TYPE_WORDS.get(w, "null" if w == "None" else w) for w in words)
            raise ValueError(f"{block}.{f.name} is {json.dumps(value)}, expected {expected}")


@dataclass
class Config:
    name: str = "run"
    model: ModelConfig = field(default_factory=ModelConfig)
    train: TrainConfig = field(default_factory=TrainConfig)

    def __post_init__(self):
        if self.train.prior_score_stride > self.model.window_frames:
            raise ValueError(f"train.prior_score_stride must be 0 or at most model.window_frames ({self.model.window_frames}), "
                             f"got {self.train.prior_score_stride}")
        room = max(self.train.prior_decode_frames - self.model.window_frames, 0)
        if self.train.continuation_l2 > room:
            raise ValueError(f"train.continuation_l2 scores frames of the clip past the window, which a batch holds only "
                             f"with train.prior_decode_frames: at most {room} here "
                             f"(prior_decode_frames - window_frames), got {self.train.continuation_l2}")
        if self.train.window_overhang >= self.model.window_frames:
            raise ValueError(f"train.window_overhang must be less than model.window_frames ({self.model.window_frames}), "
                             f"got {self.train.window_overhang}")

    def to_dict(self) -> dict:
        return {"name": self.name, "model": self.model.to_dict(), "train": dataclasses.asdict(self.train)}

    @classmethod
    def from_dict(cls, d: dict) -> "Config":
        unknown = sorted(set(d) - {"name", "model", "train", "comment", "base"})
        if unknown:
            raise ValueError(f"unknown config key(s) {unknown}; allowed top-level keys: name, model, train, comment, base")
        if "base" in d:
            raise ValueError("a config's \"base\" is read by load_config (it names another config file)")
        train = dict(d.get("train", {}))
        t_known = {f.name for f in dataclasses.fields(TrainConfig)}
        bad = sorted(set(train) - t_known)
        if bad:
            raise ValueError(f"unknown train config key(s) {bad}; known keys: {sorted(t_known)}")
        if not isinstance(d.get("name", "run"), str):
            raise ValueError(f"name is {json.dumps(d['name'])}, expected a string")
        for block in ("model", "train"):
            if not isinstance(d.get(block, {}), dict):
                raise ValueError(f"{block} is {json.dumps(d[block])}, expected an object")
        check_types(ModelConfig, dict(d.get("model", {})), "model")
        check_types(TrainConfig, train, "train")
        return cls(name=d.get("name", "run"), model=ModelConfig.from_dict(dict(d.get("model", {}))),
                   train=TrainConfig(**train))


def _read(path: str, seen: tuple = ()) -> dict:
    """The config file as a dict, its "base" resolved: `"base": "other.json"` (a path relative to
    this file) takes the other config's model and train blocks, with this file's keys over each, so
    a config states only what differs from its base; the name and the comment are this file's own."""
    if os.path.abspath(path) in seen:
        raise ValueError(f"{path}: its \"base\" chain comes back to itself")
    with open(path) as f:
        try:
            d = json.load(f)
        except json.JSONDecodeError as e:
            raise ValueError(f"{path}: not valid JSON ({e})") from None
    if not isinstance(d, dict):
        raise ValueError(f"{path}: expected a JSON object")
    base = d.pop("base", None)
    if base is None:
        return d
    if not isinstance(base, str):
        raise ValueError(f"{path}: \"base\" must be the path of another config file")
    base_path = os.path.join(os.path.dirname(path), base)
    if not os.path.exists(base_path):
        raise ValueError(f"{path}: its base {base_path} does not exist")
    inherited = _read(base_path, seen + (os.path.abspath(path),))
    return {**d, **{block: {**inherited.get(block, {}), **d.get(block, {})} for block in ("model", "train")}}


def load_config(path: str) -> Config:
    d = _read(path)
    try:
        return Config.from_dict(d)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{path}: {e}") from None


def repo_path(p: str) -> str:
    return p if os.path.isabs(p) else os.path.join(REPO_ROOT, p)
