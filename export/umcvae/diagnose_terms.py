"""`python -m umcvae.diagnose terms CKPT --config CFG --add TERM ...`: which training term stops the limbs.

From a training checkpoint of a plain autoencoder (a run with `train.autoencoder_steps`, saved before
or at that step), train on for --steps with pose L2 plus only the named terms of CFG's recipe, at a
constant learning rate (CFG's train.lr), and print `diagnose generate`'s ratios before and after:

    kl           train.lambda_kl                 the KL term
    prior        train.prior_z_rate, prior_loss  windows decoded from a prior z (their own loss)
    adversary    train.lambda_agnostic           the action classifier on mu
    vertex       train.lambda_vertex             vertex L2 through the body's skinning

No term: the autoencoder trained on (the control). One JSON line per checkpoint ("before", "after").
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import tempfile

TERMS = ("kl", "prior", "adversary", "vertex")


def recipe_with(tc, terms) -> object:
    """tc with every term not in `terms` switched off, a constant lr and no plain-autoencoder steps."""
    off = {"kl": {"lambda_kl": 0.0}, "prior": {"prior_z_rate": 0.0}, "adversary": {"lambda_agnostic": 0.0},
           "vertex": {"lambda_vertex": 0.0}}
    changes = {"autoencoder_steps": 0, "min_lr_ratio": 1.0, "warmup_steps": 0, "minutes": None}
    for term in TERMS:
        if term not in terms:
            changes.update(off[term])
    return dataclasses.replace(tc, **changes)


def run_terms(checkpoint: str, config: str, terms, steps: int, data: str, body: str) -> list[dict]:
    import torch
    from umcvae.diagnose_generate import generate_rung
    from umcvae.train import Trainer
    from umcvae.train_utils.config import load_config
    torch.set_num_threads(1)
    cfg = load_config(config)
    cfg = dataclasses.replace(cfg, train=recipe_with(cfg.train, terms))
    rows = [{"at": "before", "terms": sorted(terms), **generate_rung(checkpoint, data, body)}]
    with tempfile.TemporaryDirectory() as run_dir:
        trainer = Trainer(cfg, run_dir, quiet=True)
        trainer.restore(checkpoint, fresh_adversary=True, allow_config_change=True)  # a plain autoencoder has no classifier on mu
        start = trainer.step
        trainer.planned_steps = start + steps
        for _ in range(steps):
            last = trainer.train_step()
        trainer.save()
        rows.append({"at": "after", "terms": sorted(terms), "steps": [start, trainer.step],
                     "pose": round(last["pose"], 5),
                     **generate_rung(os.path.join(run_dir, "checkpoint.pt"), data, body)})
    return rows


def main(argv) -> int:
    p = argparse.ArgumentParser(prog="python -m umcvae.diagnose terms", description=__doc__.split("\n")[0])
    p.add_argument("checkpoint", help="a training checkpoint (runs/<name>/checkpoint.pt)")
    p.add_argument("--config", required=True, help="the recipe the terms are taken from")
    p.add_argument("--add", action="append", default=[], choices=TERMS, help="a term to train with (repeatable)")
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--body", default="public/models/body.glb")
    a = p.parse_args(argv)
    for row in run_terms(a.checkpoint, a.config, set(a.add), a.steps, a.data, a.body):
        print(json.dumps(row), flush=True)
    return 0
