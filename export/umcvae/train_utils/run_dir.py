"""What a training run's folder may hold before a command writes to it (runs/<name>/).

- A finished or started run is never replaced silently: without --resume, a folder holding
  checkpoint.pt, train.jsonl or final.json is refused unless --overwrite says to start afresh.
- Temporaries left by a killed write (`.tmp-*`, io_utils.atomic_write_bytes) are removed on start.
- On --resume, train.jsonl is cut back to the checkpoint's step (the rows a killed run logged after
  its last checkpoint are logged again by the resumed run), and the run's config and dataset must
  be the checkpoint's: a change is refused naming the keys, unless allowed, and then recorded.
"""
from __future__ import annotations

import json
import os

from umcvae.errors import InputError
from umcvae.io_utils import atomic_write_bytes

RUN_FILES = ("checkpoint.pt", "train.jsonl", "final.json")
# train keys that say how a run is executed, not how its weights are trained
OPERATIONAL_KEYS = ("num_threads", "checkpoint_minutes", "release_checkpoint")
# Train keys no longer in the config, with the value that meant "off": a checkpoint that saved
# them so resumes as it was trained (train.prior_time_offset moved half the prior-z windows'
# clocks, train.random_clock_phase every window's; neither helped and both were removed:
# docs/experiments.md).
RETIRED_TRAIN_KEYS = {"prior_time_offset": 0, "random_clock_phase": False}


def prepare_run_dir(run_dir: str, resume: bool, overwrite: bool, clean: bool = True) -> None:
    """Refuses to replace an existing run (InputError naming the way out); with `clean` (the
    process that writes: rank 0), removes stale temporaries and, with overwrite, the old run."""
    present = [f for f in RUN_FILES if os.path.exists(os.path.join(run_dir, f))]
    if not resume and present and not overwrite:
        raise InputError(run_dir, f"holds a run already ({', '.join(present)}), refused to replace it: continue it "
                                  "with --resume, give a new --name, or start it afresh with --overwrite")
    if not clean:
        return
    os.makedirs(run_dir, exist_ok=True)
    for f in os.listdir(run_dir):
        if f.startswith(".tmp-") or (not resume and f in present):
            os.remove(os.path.join(run_dir, f))


def truncate_log(run_dir: str, step: int) -> int:
    """Keeps train.jsonl's rows up to `step` (and drops a row cut short by a kill); returns the
    number of rows dropped."""
    path = os.path.join(run_dir, "train.jsonl")
    if not os.path.exists(path):
        return 0
    with open(path, "rb") as f:
        lines = f.read().splitlines(keepends=True)
    keep = []
    for line in lines:
        try:
            row = json.loads(line)
        except ValueError:
            continue
        if isinstance(row, dict) and isinstance(row.get("step"), int) and row["step"] <= step:
            keep.append(line if line.endswith(b"\n") else line + b"\n")
    if len(keep) != len(lines):
        atomic_write_bytes(path, b"".join(keep))
    return len(lines) - len(keep)


def config_changes(saved: dict, current: dict, defaults: dict) -> dict:
    """{"train.key": [checkpoint's value, the new value]} for every train key that differs (the
    operational keys aside; a key the checkpoint predates counts as its default). The model
    config is checked on its own: weights of another shape cannot be continued at all."""
    old = {**defaults, **{k: v for k, v in saved.items() if RETIRED_TRAIN_KEYS.get(k, object()) != v}}
    changes = {}
    for key in sorted(set(old) | set(current)):
        if key in OPERATIONAL_KEYS:
            continue
        a, b = old.get(key), current.get(key)
        if json.dumps(a) != json.dumps(b):  # tuples and lists compare alike
            changes[f"train.{key}"] = [a, b]
    return changes


def check_resume(path: str, checkpoint: dict, train: dict, defaults: dict, dataset_sha256: str | None,
                 allow: bool) -> dict:
    """The changes of a resume (train config keys, the dataset's sha256), {} if none; InputError
    naming them unless `allow` (--allow-config-change)."""
    changes = config_changes(checkpoint.get("config", {}).get("train", {}), train, defaults)
    saved_sha = checkpoint.get("dataset_sha256")
    if dataset_sha256 is not None and saved_sha is not None and saved_sha != dataset_sha256:
        changes["dataset_sha256"] = [saved_sha, dataset_sha256]
    if changes and not allow:
        listed = "; ".join(f"{k} {_short(k, a)} -> {_short(k, b)}" for k, (a, b) in changes.items())
        raise InputError(path, f"was trained with other settings than this --resume gives ({listed}); --resume needs the "
                               "same train config and dataset (or --allow-config-change to continue with them, recorded)")
    return changes


def _short(key: str, value) -> str:
    return f"{value[:12]}..." if key.endswith("sha256") else json.dumps(value)
