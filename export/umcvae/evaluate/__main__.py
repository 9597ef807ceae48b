"""`python -m umcvae.evaluate [--quick]`: every number of the README's metrics table.

Writes public/models/metrics.json (read by the page; the manifest embeds it on the next export),
fills the README table between its markers, and (without --quick) draws the three figures under
docs/. --quick: 2 repetitions on a subset of clips, for CI; its output goes to a temporary folder
unless --out is given, so it never overwrites the published numbers.
"""
import argparse
import json
import os
import sys
import tempfile
import time

import numpy as np
import torch

from umcvae.evaluate.data import load_real
from umcvae.evaluate.generators import OnnxGenerator, TorchGenerator
from umcvae.evaluate.protocol import evaluate_row
from umcvae.evaluate.recognizer import load_recognizer
from umcvae.evaluate.table import markdown_table, replace_between_markers
from umcvae.io_utils import atomic_write_bytes, atomic_write_json

ABLATIONS = ("umcvae_equal_budget", "wo_in", "wo_film", "wo_lr")


def subset(real, per_class: int, rng):
    """Keep at most per_class train clips (and per_class // 2 test clips) of each action."""
    def pick(clips, n):
        keep = []
        for a in np.unique(real.action[clips]):
            members = clips[real.action[clips] == a]
            keep.extend(rng.choice(members, size=min(n, len(members)), replace=False))
        return np.sort(np.array(keep))
    real.train, real.test = pick(real.train, per_class), pick(real.test, max(2, per_class // 2))
    return real


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--models", default="public/models")
    p.add_argument("--recognizer", default="export/checkpoints/recognizer_bandai10.pt")
    p.add_argument("--ablations", default="export/checkpoints/ablations")
    p.add_argument("--out", default=None, help="metrics.json path (default: <models>/metrics.json; temp with --quick)")
    p.add_argument("--readme", default="README.md")
    p.add_argument("--reps", type=int, default=20)
    p.add_argument("--length", type=int, default=64)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--no-figures", action="store_true")
    p.add_argument("--checkpoint", default="export/checkpoints/umcvae_bandai10.pt",
                   help="the shipped model's torch checkpoint (its encoders draw the latent-space figure)")
    p.add_argument("--compliance", nargs="*", default=["export/checkpoints/umcvae_bandai10.pt",
                                                        "export/checkpoints/phases/umcvae_bandai10_phase4.pt",
                                                        "export/checkpoints/phases/umcvae_bandai10_phase2.pt"],
                   help="torch checkpoints whose label compliance is decomposed (umcvae.evaluate.compliance)")
    p.add_argument("--aug-steps", type=int, default=1500,
                   help="training steps of each recognizer of the augmentation figure")
    args = p.parse_args(argv)
    torch.set_num_threads(os.cpu_count() or 1)
    t0 = time.time()
    from umcvae.motion_joints import JointsFromPoses
    if not os.path.exists(args.data):
        print(f"error: {args.data} not found: run `python -m umcvae.data.prepare` first", file=sys.stderr)
        return 2
    real, names = load_real(args.data)
    recognizer, rec_blob = load_recognizer(args.recognizer)
    joints_fn = JointsFromPoses(os.path.join(args.models, "body.glb"))
    reps = 2 if args.quick else args.reps
    if args.quick:
        real = subset(real, 12, np.random.default_rng(0))
    rows, missing = [], []

    def add(name, generator, minutes, steps=None):
        t = time.time()
        row = {"name": name, "train_minutes": minutes, "train_steps": steps,
               **evaluate_row(generator, real, recognizer, joints_fn, reps, args.length)}
        rows.append(row)
        print(json.dumps({"row": name, "seconds": round(time.time() - t, 1),
                          **{k: round(row[k]["mean"], 4) for k in ("fid_tr", "fid_te", "acc", "div", "mm")}}), flush=True)

    add("real", None, None)
    shipped = OnnxGenerator(args.models)
    shipped_model = shipped.manifest.get("model") or {}
    add("umcvae", shipped, shipped_model.get("train_minutes"), shipped_model.get("steps"))
    for name in ABLATIONS:
        ckpt = os.path.join(args.ablations, f"{name}.pt")
        if not os.path.exists(ckpt):
            missing.append(name)
            continue
        bank = os.path.join(args.ablations, f"{name}_bank.npz")
        gen = TorchGenerator(ckpt, bank if os.path.exists(bank) else None)
        add(name, gen, gen.ckpt.get("train_minutes"), gen.ckpt.get("steps"))

    result = {
        "dataset": os.path.splitext(os.path.basename(args.data))[0],
        "protocol": {"repetitions": reps, "length_frames": args.length, "diversity_pairs": 200,
                     "multimodality_pairs_per_action": 20, "samples": "one per real training sequence",
                     "quick": args.quick, "ci95": "1.96 * std / sqrt(repetitions)",
                     "command": "python -m umcvae.evaluate" + (" --quick" if args.quick else "")},
        "recognizer": {"acc_real_test": rec_blob["acc_real_test"], "file": os.path.basename(args.recognizer)},
        "rows": rows, "missing_rows": missing,
    }
    if not args.quick:
        from umcvae.evaluate.compliance import compliance
        result["compliance"] = [compliance(c, real, recognizer, joints_fn, args.length)
                                for c in args.compliance if os.path.exists(c)]
    if not args.quick and not args.no_figures:
        from umcvae.evaluate.figures import all_figures
        result["figures"] = all_figures(shipped, real, recognizer, joints_fn, names, args, rec_blob)
    result["seconds"] = round(time.time() - t0, 1)
    out = args.out or (os.path.join(tempfile.mkdtemp(), "metrics.json") if args.quick
                       else os.path.join(args.models, "metrics.json"))
    atomic_write_json(out, result)
    if not args.quick and os.path.exists(args.readme):
        text = open(args.readme).read()
        atomic_write_bytes(args.readme, replace_between_markers(text, markdown_table(result)).encode())
    print(markdown_table(result))
    print(json.dumps({"metrics": out, "seconds": result["seconds"]}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
