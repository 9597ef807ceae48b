"""Clips longer than the training windows: how each action fares past frame 64, on the page's clock
(umcvae.decoder_clock: a cyclic action's clock restarts) and on a plain one (t = 0..T-1).

    python -m umcvae.evaluate.long_clips [--frames 200] [--n 24] [--json docs/long_clips.json] [--readme README.md]
    python -m umcvae.evaluate.long_clips --render docs/long_clips.json --readme README.md

--readme fills the README's table between <!-- long-clips:start --> and <!-- long-clips:end -->;
--render writes it from a saved result without decoding.

The exported decoder and bank (public/models, what the page runs, without the foot lock) decode
`n` clips of `frames` frames per action, z ~ N(0, I) and a random bank entry; the same z and
entries on both clocks. Each clip is cut into 64-frame windows 4 frames apart from each other
([0, 64), [68, 132), [136, 200) for 200 frames), each re-based to start at the origin facing +Z as
the training windows do, and scored by window: the recognizer's accuracy, and the dynamics over
real test windows' (umcvae.evaluate.dynamics: ankles of locomotion, wrists of the hand actions,
steps and swings per second).
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from umcvae.cli import command

WINDOW, GAP = 64, 4
README_MARKERS = ("<!-- long-clips:start -->", "<!-- long-clips:end -->")


def windows_of(frames: int) -> list[tuple[int, int]]:
    """The 64-frame windows a clip of `frames` frames is scored on, 4 frames apart."""
    return [(a, a + WINDOW) for a in range(0, frames - WINDOW + 1, WINDOW + GAP)]


def decode(gen, actions: np.ndarray, frames: int, page_clock: bool, rng: np.random.Generator) -> np.ndarray:
    """-> [N, frames, 147]: the generator's own draws, on the page's clock or a plain one."""
    if page_clock:
        return gen.generate(actions, frames, rng)
    from umcvae.evaluate.generators import BankGenerator
    return BankGenerator.generate(gen, actions, frames, rng)  # decode() with its default clock


def score(poses: np.ndarray, actions: np.ndarray, names, joints_fn, recognizer, real_dyn) -> list[dict]:
    import torch

    from umcvae.evaluate.dynamics import dynamics, ratios_to_real
    from umcvae.evaluate.recognizer import extract
    from umcvae.train_utils.windows import canonicalize
    out = []
    for a, b in windows_of(poses.shape[1]):
        w = canonicalize(torch.from_numpy(np.ascontiguousarray(poses[:, a:b]))).numpy()
        joints = joints_fn(w)
        logits, _ = extract(recognizer, joints)
        ratios = ratios_to_real(dynamics(joints, actions, names), real_dyn)
        hit = logits.argmax(1) == actions
        out.append({"frames": [a, b], "accuracy": float(hit.mean()), "ratios": ratios,
                    "accuracy_by_action": {names[i]: float(hit[actions == i].mean()) for i in np.unique(actions)}})
    return out


def main_table(result: dict) -> str:
    """A Markdown table: per window and clock, the accuracy and the mean dynamics ratios of the
    cyclic locomotion (walk, run), the turns, the waves and the raise-ups."""
    names = result["names"]
    groups = {"steady": [n for n in names if n in ("walk", "run")], "turns": [n for n in names if "turn" in n],
              "waves": [n for n in names if n.startswith("wave")], "raises": [n for n in names if n.startswith("raise")]}
    lines = ["| frames | clock | accuracy | walk, run: ankles | steps/s | turns: ankles | waves: wrists | swings/s "
             "| raise-ups: wrists |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]

    def mean(r: dict, group: str, key: str) -> str:
        vals = [r[a][key] for a in groups[group] if key in r.get(a, {})]
        return f"{np.mean(vals):.2f}" if vals else "-"
    for k, (a, b) in enumerate(windows_of(result["frames"])):
        for clock in ("page", "plain"):
            w = result[clock][k]
            r = w["ratios"]
            lines.append(f"| {a}-{b} | {clock} | {100 * w['accuracy']:.0f}% | {mean(r, 'steady', 'ankles')} | "
                         f"{mean(r, 'steady', 'steps_per_s')} | {mean(r, 'turns', 'ankles')} | {mean(r, 'waves', 'wrists')} | "
                         f"{mean(r, 'waves', 'swings_per_s')} | {mean(r, 'raises', 'wrists')} |")
    return "\n".join(lines)


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--models", default="public/models")
    p.add_argument("--recognizer", default="export/checkpoints/recognizer_bandai10.pt")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--frames", type=int, default=200)
    p.add_argument("--n", type=int, default=24, help="clips per action")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--json", default=None, help="write the result here")
    p.add_argument("--readme", default=None, help="a README with <!-- long-clips:start/end --> markers to fill")
    p.add_argument("--render", default=None, help="a saved result (--json) to write the table from, no decoding")
    a = p.parse_args(argv)
    if a.render:
        try:
            with open(a.render) as f:
                result = json.load(f)
            table = main_table(result)
        except (OSError, ValueError, KeyError, TypeError) as e:
            print(f"error: {a.render}: not a long-clips result ({type(e).__name__}: {e})", file=sys.stderr)
            return 2
        print(table)
        return fill_readme(a.readme, table) if a.readme else 0
    if a.frames < WINDOW or a.n < 1:
        p.error(f"--frames must be >= {WINDOW} and --n >= 1")
    for path in (a.recognizer, a.data, os.path.join(a.models, "manifest.json")):
        if not os.path.exists(path):
            print(f"error: {path}: no such file", file=sys.stderr)
            return 2
    import torch

    from umcvae.evaluate.data import load_real
    from umcvae.evaluate.dynamics import dynamics
    from umcvae.evaluate.generators import OnnxGenerator
    from umcvae.evaluate.recognizer import load_recognizer
    from umcvae.evaluate.windows import real_windows
    from umcvae.motion_joints import JointsFromPoses
    torch.set_num_threads(a.threads)
    gen = OnnxGenerator(a.models, threads=a.threads)
    names = [x["name"] for x in gen.manifest["actions"]]
    recognizer, _ = load_recognizer(a.recognizer)
    joints_fn = JointsFromPoses(os.path.join(a.models, gen.manifest["body"]["file"]))
    real, _ = load_real(a.data)
    clips = real.test
    real_dyn = dynamics(joints_fn(real_windows(real.frames, real.clip_start, real.clip_length, clips, WINDOW,
                                               np.random.default_rng(a.seed + 1))), real.action[clips], names)
    actions = np.repeat(np.arange(len(names)), a.n)
    result = {"frames": a.frames, "n": a.n, "seed": a.seed, "names": names, "clock": gen.manifest.get("clock")}
    for clock in ("page", "plain"):
        poses = decode(gen, actions, a.frames, clock == "page", np.random.default_rng(a.seed))
        result[clock] = score(poses, actions, names, joints_fn, recognizer, real_dyn)
    table = main_table(result)
    print(table)
    if a.json:
        tmp = a.json + ".tmp"
        with open(tmp, "w") as f:
            json.dump(result, f, indent=1)
        os.replace(tmp, a.json)
    return fill_readme(a.readme, table) if a.readme else 0


def fill_readme(path: str, table: str) -> int:
    """Write `table` between the README's long-clips markers; 2 with a message if it has none."""
    from umcvae.evaluate.table import fill_between_markers
    try:
        fill_between_markers(path, table, *README_MARKERS)
    except ValueError as e:
        print(f"error: {path}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
