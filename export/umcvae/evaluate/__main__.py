"""`python -m umcvae.evaluate [--quick]`: every number of the README's metrics table.

Writes public/models/metrics.json (read by the page; the manifest embeds it on the next export),
fills the table of docs/results.md between its markers, and (without --quick) draws the three figures under
docs/. --quick: 2 repetitions on a subset of clips, for CI; its output goes to a temporary folder
unless --out is given, so it never overwrites the published numbers.
"""
import argparse
import json
import os
import sys
import tempfile
import time

from umcvae.cli import command
from umcvae.cores import usable_cores
from umcvae.evaluate.figures import VARIABLE_LENGTHS
from umcvae.evaluate.protocol import METRICS, summarise
from umcvae.evaluate.recognizer import load_recognizer
from umcvae.evaluate.tasks import Settings, ablation_files, run_tasks
from umcvae.evaluate.table import fill_between_markers, markdown_table
from umcvae.io_utils import atomic_write_json

ABLATIONS = ("umcvae_equal_budget", "shipped_equal_budget", "wo_in", "wo_film", "wo_lr")


def train_record(name: str, manifest: dict, ablations: str) -> tuple:
    """(train_minutes, steps) of a row's model: the manifest's for the shipped one, the checkpoint's
    for an ablation, none for the real data."""
    if name == "real":
        return None, None
    if name in ("umcvae", "umcvae_no_lock"):
        model = manifest.get("model") or {}
        return model.get("train_minutes"), model.get("steps")
    from umcvae.io_utils import load_checkpoint
    ckpt = load_checkpoint(ablation_files(ablations, name)[0], "an ablation's UM-CVAE checkpoint")
    return ckpt.get("train_minutes"), ckpt.get("steps")


def table_rows(done: dict, row_names: tuple, reps: int, manifest_path: str, ablations: str) -> list[dict]:
    """The rows of metrics.json from the "rep" tasks' per-repetition values, in repetition order."""
    with open(manifest_path) as f:
        manifest = json.load(f)
    rows = []
    for name in row_names:
        per_rep = [done[("rep", s, row_names)] for s in range(reps)]
        minutes, steps = train_record(name, manifest, ablations)
        rows.append({"name": name, "train_minutes": minutes, "train_steps": steps,
                     **summarise([r["rows"][name] for r in per_rep]),
                     "seconds": round(sum(r["seconds"][name] for r in per_rep), 1)})
        print(json.dumps({"row": name, "seconds": rows[-1]["seconds"],
                          **{k: round(rows[-1][k]["mean"], 4) for k in METRICS}}), flush=True)
    return rows


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--models", default="public/models")
    p.add_argument("--recognizer", default="export/checkpoints/recognizer_bandai10.pt")
    p.add_argument("--ablations", default="export/checkpoints/ablations")
    p.add_argument("--out", default=None, help="metrics.json path (default: <models>/metrics.json; temp with --quick)")
    p.add_argument("--readme", default="docs/results.md", help="a Markdown file with the metrics markers to fill")
    p.add_argument("--reps", type=int, default=20)
    p.add_argument("--length", type=int, default=64)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--no-figures", action="store_true")
    p.add_argument("--checkpoint", default="export/checkpoints/umcvae_bandai10.pt",
                   help="the shipped model's torch checkpoint (its encoders draw the latent-space figure)")
    p.add_argument("--compliance", nargs="*", default=["export/checkpoints/umcvae_bandai10.pt"],
                   help="torch checkpoints whose label compliance is decomposed (umcvae.evaluate.compliance)")
    p.add_argument("--aug-steps", type=int, default=1500,
                   help="training steps of each recognizer of the augmentation figure")
    p.add_argument("--docs", default="docs", help="folder of the three figures")
    p.add_argument("--long-clips", default="docs/long_clips.json",
                   help="a `python -m umcvae.evaluate.long_clips --json` result, kept in metrics.json when it is of "
                        "the models' decoder")
    p.add_argument("--workers", type=int, default=usable_cores(),
                   help="worker processes of one thread each (umcvae.evaluate.tasks); 1: this process, every core")
    args = p.parse_args(argv)
    t0 = time.time()
    if not os.path.exists(args.data):
        print(f"error: {args.data}: no such file: run `python -m umcvae.data.prepare` first", file=sys.stderr)
        return 2
    if args.workers < 1:
        print(f"error: --workers must be >= 1, got {args.workers}", file=sys.stderr)
        return 2
    reps = 2 if args.quick else args.reps
    cores = usable_cores()
    settings = Settings(data=args.data, models=args.models, recognizer=args.recognizer, ablations=args.ablations,
                        checkpoint=args.checkpoint, length=args.length, aug_steps=args.aug_steps, quick=args.quick,
                        threads=cores if args.workers == 1 else max(1, cores // args.workers))
    present = [n for n in ABLATIONS if os.path.exists(ablation_files(args.ablations, n)[0])]
    missing = [n for n in ABLATIONS if n not in present]
    with open(os.path.join(args.models, "manifest.json")) as f:
        locked = any(step["name"] == "foot_lock" for step in json.load(f).get("motion_steps", []))
    row_names = ("real", "umcvae", *(("umcvae_no_lock",) if locked else ()), *present)
    tasks = [("rep", s, row_names) for s in range(reps)]
    compliance_ckpts = [] if args.quick else [c for c in args.compliance if os.path.exists(c)]
    tasks += [("compliance", c) for c in compliance_ckpts]
    figures = not args.quick and not args.no_figures
    docs = args.docs
    if figures:
        os.makedirs(docs, exist_ok=True)
        tasks += [("varlen", n) for n in VARIABLE_LENGTHS]
        tasks += [("aug", False), ("aug", True), ("latent", os.path.join(docs, "latent_space.png"))]
    done = run_tasks(tasks, settings, min(args.workers, len(tasks)))

    rows = table_rows(done, row_names, reps, os.path.join(args.models, "manifest.json"), args.ablations)
    for row in rows:
        if row["name"] == "umcvae":
            row["foot_lock"] = locked
    _, rec_blob = load_recognizer(args.recognizer)
    result = {
        "dataset": os.path.splitext(os.path.basename(args.data))[0],
        "protocol": {"repetitions": reps, "length_frames": args.length, "diversity_pairs": 200,
                     "multimodality_pairs_per_action": 20, "samples": "one per real training sequence",
                     "quick": args.quick, "ci95": "1.96 * std / sqrt(repetitions)",
                     "command": "python -m umcvae.evaluate" + (" --quick" if args.quick else ""),
                     "workers": min(args.workers, len(tasks)), "threads_per_worker": settings.threads},
        "recognizer": {"acc_real_test": rec_blob["acc_real_test"], "file": os.path.basename(args.recognizer)},
        "rows": rows, "missing_rows": missing,
    }
    if compliance_ckpts:
        result["compliance"] = [done[("compliance", c)] for c in compliance_ckpts]
    if figures:
        from umcvae.evaluate.figures import plot_augmentation, plot_variable_length
        result["figures"] = {
            "variable_length": plot_variable_length({n: done[("varlen", n)] for n in VARIABLE_LENGTHS},
                                                    os.path.join(docs, "variable_length.png")),
            "latent": done[("latent", os.path.join(docs, "latent_space.png"))],
            "augmentation": plot_augmentation(done[("aug", False)]["acc"], done[("aug", True)]["acc"],
                                              done[("aug", True)]["generated"], args.aug_steps,
                                              os.path.join(docs, "augmentation.png")),
        }
    from umcvae.evaluate.long_clips import of_models
    long_clips = of_models(args.long_clips, args.models)
    if long_clips is not None:  # the length table, as measured on this decoder
        result["long_clips"] = long_clips
    result["seconds"] = round(time.time() - t0, 1)
    out = args.out or (os.path.join(tempfile.mkdtemp(), "metrics.json") if args.quick
                       else os.path.join(args.models, "metrics.json"))
    atomic_write_json(out, result)
    if not args.quick and os.path.exists(args.readme):
        fill_between_markers(args.readme, markdown_table(result))
    print(markdown_table(result))
    print(json.dumps({"metrics": out, "seconds": result["seconds"]}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
