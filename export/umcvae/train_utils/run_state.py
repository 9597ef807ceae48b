"""A run's random state and its release: what a checkpoint holds besides weights and optimizer."""
from __future__ import annotations

import os
import random

import numpy as np
import torch

from umcvae.io_utils import atomic_torch_save, load_checkpoint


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
    """Weights only: what export, evaluation and the bank need (one run: its steps and minutes).

    The weights are stored as float16 (half the file; loading casts them back to the model's
    float32), so what evaluation, the bank and the export read is exactly what is committed."""
    minutes = round(state["elapsed_s"] / 60, 2)
    phases = [{"name": state["config"]["name"], "steps": state["step"], "minutes": minutes}]
    weights = {k: v.half() if v.is_floating_point() else v for k, v in state["model"].items()}
    return {"config": state["config"], "model": weights, "weights_dtype": "float16", "steps": state["step"],
            "train_minutes": minutes, "phases": phases,
            "final_losses": state.get("last_losses"),
            "dataset": state["config"]["train"]["dataset_name"], "fps": state.get("fps", 20),
            "action_names": state.get("action_names"), "style_names": state.get("style_names"),
            "dataset_sha256": state.get("dataset_sha256"), "train_clips": state.get("train_clips")}


# What an evaluation row needs to decode from its committed bank: the decoder (and the bias
# ablation's per-action bias, its only "bank").
DECODER_PARTS = ("decoder", "action_bias")


def decoder_only(rel: dict) -> dict:
    """A release without the encoders and the FiLM generator (about a sixth of the file): what an
    evaluation row keeps once its bank is built; its decoder's weights are unchanged."""
    kept = {k: v for k, v in rel["model"].items() if k.split(".")[0] in DECODER_PARTS}
    return {**rel, "model": kept, "parts": sorted({k.split(".")[0] for k in kept})}


def write_release(run_dir: str, out: str, decoder: bool = False) -> dict:
    """The release of a run folder, or of an older release file (its weights stored as float16);
    decoder: only the parts an evaluation row needs (decoder_only)."""
    if os.path.isfile(run_dir):
        rel = load_checkpoint(run_dir, "a release checkpoint (--release FILE) or a run folder (--release RUN_DIR)",
                              keys=("config", "model", "steps", "phases"))
        rel = {**rel, "model": {k: v.half() if v.is_floating_point() else v for k, v in rel["model"].items()},
               "weights_dtype": "float16"}
    else:
        state = load_checkpoint(os.path.join(run_dir, "checkpoint.pt"), "a training run checkpoint (--release RUN_DIR)",
                                keys=("config", "model", "step", "elapsed_s"))
        rel = release_dict(state)
    if decoder:
        rel = decoder_only(rel)
    atomic_torch_save(rel, out)
    return rel
