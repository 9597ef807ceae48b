"""The evaluation's equal-budget rows as models the page can load: `python -m umcvae.rows` exports
every row (`python -m umcvae.export --row NAME` one), into public/models/NAME/ (git-ignored).

A row's checkpoint and FiLM bank are export/checkpoints/ablations/NAME.pt and NAME_bank.npz
(scripts/train-ablations.sh); w/o FiLM has no bank: its modulation is ACTOR's action bias, so its
"bank" is one entry per action, gamma = 1 and beta = the action's bias, as the evaluation decodes
it (umcvae.evaluate.generators.TorchGenerator). The folder is a complete export (the shipped
body and metrics.json copied in), so it loads and validates like the shipped one.
"""
import os
import shutil
import sys

import numpy as np

from umcvae.evaluate.tasks import ablation_files
from umcvae.model_index import ABLATIONS_DIR, MODELS_DIR, ROWS, row_entry


def row_sources(name: str, ablations: str = ABLATIONS_DIR) -> tuple[str, str | None]:
    """(checkpoint, bank or None for an action-bias row); a missing file raises FileNotFoundError
    naming the command that makes it."""
    row_entry(name)  # an unknown name: ValueError listing the rows
    ckpt, bank = ablation_files(ablations, name)
    if not os.path.exists(ckpt):
        raise FileNotFoundError(f"{ckpt}: no such file (train the row with `bash scripts/train-ablations.sh {name}`)")
    return ckpt, (bank if os.path.exists(bank) else None)


def action_bias_bank(model, ckpt: dict) -> dict:
    """The bank of a row without FiLM: one entry per action, gamma = 1, beta = its bias."""
    import torch
    if model.cfg.uses_aawe:
        raise ValueError("a FiLM model needs its bank file (python -m umcvae.bank)")
    actions = torch.arange(model.cfg.num_actions)
    with torch.no_grad():
        gamma, beta = model.modulation(None, actions)
    n = len(actions)
    return {"film": torch.cat((gamma, beta), 1).numpy().astype(np.float32), "action": np.arange(n),
            "style": np.zeros(n, dtype=np.int64), "clip": np.array(["(action bias)"] * n),
            "window_start": np.zeros(n, dtype=np.int64),
            "action_names": np.array(ckpt["action_names"]), "style_names": np.array(["action-bias"])}


def prepare_sub_folder(out: str, models_dir: str, with_metrics: bool, body_file: str = "body.glb") -> None:
    """A sub-folder model gets the shipped body (and, for a row, the evaluation's metrics.json:
    every row is in it), so it loads and validates like the shipped one."""
    os.makedirs(out, exist_ok=True)
    for name in (body_file,) + (("metrics.json",) if with_metrics else ()):
        src = os.path.join(models_dir, name)
        if os.path.exists(src):
            shutil.copyfile(src, os.path.join(out, name))


def main(argv=None) -> int:
    """`python -m umcvae.rows [--out public/models]`: every row whose checkpoint is present."""
    import argparse
    from umcvae.export import main as export_main
    p = argparse.ArgumentParser(description="export every equal-budget row of the evaluation as a model folder")
    p.add_argument("--out", default=MODELS_DIR)
    args = p.parse_args(argv)
    status = 0
    for name in ROWS:
        status = max(status, export_main(["--row", name, "--out", args.out]))
    return status


if __name__ == "__main__":
    sys.exit(main())
