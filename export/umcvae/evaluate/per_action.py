"""`python -m umcvae.evaluate.per_action --metrics M [--data D] [--readme R]`: each action of an
evaluated model, from its metrics.json: the recognizer's accuracy on the model's samples and on real
test windows, the scored limb's speed (ankles for locomotion, wrists for the rest;
umcvae.data.action_kinds) against real, and how many training clips the action has.

It reads what `python -m umcvae.evaluate` wrote (its rows "real" and "umcvae", their
"acc_by_action" and "dynamics"), so it costs no decoding; it shows what few clips do to an action
(bandai18's eight actions of 15 clips each). Prints the markdown table; with --readme it fills the
block between `<!-- per-action:start -->` and `<!-- per-action:end -->`.
"""
from __future__ import annotations

import argparse
import json
import os

import numpy as np

from umcvae.cli import command
from umcvae.data.action_kinds import limb_of
from umcvae.evaluate.table import fill_between_markers

START, END = "<!-- per-action:start -->", "<!-- per-action:end -->"


def per_action(metrics: dict, train_clips: dict | None = None) -> list[dict]:
    """-> [{action, clips, acc, acc_real, limb, speed, speed_real}] in the metrics' action order."""
    rows = {r["name"]: r for r in metrics["rows"]}
    missing = [n for n in ("real", "umcvae") if n not in rows or "acc_by_action" not in rows[n]]
    if missing:
        raise ValueError(f"rows {missing} have no per-action accuracy: re-run `python -m umcvae.evaluate`")
    real, model = rows["real"], rows["umcvae"]
    out = []
    for action, acc in model["acc_by_action"].items():
        limb = limb_of(action)
        out.append({"action": action, "clips": (train_clips or {}).get(action), "acc": acc,
                    "acc_real": real["acc_by_action"].get(action), "limb": limb,
                    "speed": model["dynamics"][action][limb], "speed_real": real["dynamics"][action][limb]})
    return out


def train_clip_counts(data: str) -> dict:
    """{action name: its clips in the training split} of a prepared dataset file."""
    with np.load(data, allow_pickle=False) as d:
        names, action, train = [str(n) for n in d["action_names"]], d["action"], d["split"] == 0
        return {n: int(((action == a) & train).sum()) for a, n in enumerate(names)}


def markdown(rows: list[dict]) -> str:
    lines = ["| action | training clips | accuracy % (real test windows %) | limb | speed cm/frame (real) | / real |",
             "| --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        clips = "" if r["clips"] is None else str(r["clips"])
        real_acc = "" if r["acc_real"] is None else f" ({100 * r['acc_real']:.0f})"
        lines.append(f"| {r['action']} | {clips} | {100 * r['acc']:.0f}{real_acc} | {r['limb']} | "
                     f"{r['speed']:.2f} ({r['speed_real']:.2f}) | {r['speed'] / r['speed_real']:.2f}x |")
    return "\n".join(lines)


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--metrics", default="public/models/metrics.json")
    p.add_argument("--data", default=None, help="the dataset file, for each action's training clips (default: the metrics' dataset in data/)")
    p.add_argument("--readme", default=None, help="a Markdown file with the per-action markers to fill")
    a = p.parse_args(argv)
    with open(a.metrics) as f:
        metrics = json.load(f)
    data = a.data or os.path.join("data", f"{metrics['dataset']}.npz")
    counts = train_clip_counts(data) if os.path.exists(data) else None
    table = markdown(per_action(metrics, counts))
    print(table)
    if a.readme:
        fill_between_markers(a.readme, table, START, END)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
