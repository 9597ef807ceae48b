"""Clips longer than the training windows, as the page gives them: how each action fares window by
window up to frame 300.

    python -m umcvae.evaluate.long_clips [--frames 300] [--n 24] [--json docs/long_clips.json]
                                         [--figure docs/long_clips.png] [--readme docs/results.md]
    python -m umcvae.evaluate.long_clips --render docs/long_clips.json [--figure ...] [--readme ...]

--readme fills the table between <!-- long-clips:start --> and <!-- long-clips:end -->; --render
writes the table and the figure from a saved result without decoding.

The exported decoder and bank (public/models, what the page runs) decode `n` clips of `frames`
frames per action (z ~ N(0, I), a random bank entry of the action), one pass on one clock, and the
manifest's motion steps (umcvae.motion.run) make it the page's. Each clip is cut into 64-frame windows
([0, 64), [64, 128), ... and the last 64 frames), each re-based to start at the origin facing +Z as
the training windows do, and scored per window and action: the recognizer's accuracy; the limb
speed (ankles for locomotion, wrists for the hand actions) and the steps or swings per second over
real test windows' (umcvae.evaluate.dynamics); the root's speed over the real windows' of that
action. Per action over the whole clips: the largest one-frame root step against 1.5x the real
clips' 99th percentile (umcvae.evaluate.root_steps), the least move along the heading over 4
frames (a slide back), and the largest one-frame move of the action's limb relative to the pelvis
against the real clips' 99th percentile of the same (a hand that drops in a frame or two). Per
action and window: what the recognizer reads the clips as, the real test clips that reach that
window scored the same way (none, past the real clips' lengths), and the turns' heading at the
window's end.
"""
from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

from umcvae.cli import command
from umcvae.data import action_kinds

WINDOW = 64
README_MARKERS = ("<!-- long-clips:start -->", "<!-- long-clips:end -->")


def windows_of(frames: int) -> list[tuple[int, int]]:
    """The 64-frame windows a clip of `frames` frames is scored on: back to back, and the last 64."""
    out = [(a, a + WINDOW) for a in range(0, frames - WINDOW + 1, WINDOW)]
    if out and out[-1][1] < frames:
        out.append((frames - WINDOW, frames))
    return out


def of_decoder(result: dict, decoder_sha256: str) -> bool:
    """Whether a saved result was measured on this decoder (its sha256) and has windows."""
    return result.get("protocol", {}).get("decoder_sha256") == decoder_sha256 and bool(result.get("windows"))


def of_models(path: str, models: str) -> dict | None:
    """The saved result at `path` when it is of the decoder in the models folder `models`, else None."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        result = json.load(f)
    with open(os.path.join(models, "manifest.json")) as f:
        m = json.load(f)
    return result if of_decoder(result, m["files"][m["decoder"]["file"]]["sha256"]) else None


def held_frames(result: dict, decoder_sha256: str, keep: float = 0.95) -> int | None:
    """How long a clip of this decoder holds its action, as measured: the end of the last 64-frame
    window, counted from frame 0 without a gap, recognised at least `keep` x as often as the first.
    None when the result is of another decoder (its sha256) or has no windows."""
    if not of_decoder(result, decoder_sha256):
        return None
    first = result["windows"][0]["accuracy"]
    held = None
    for w in result["windows"]:
        if w["accuracy"] < keep * first:
            break
        held = int(w["frames"][1])
    return held


def root_speed(poses: np.ndarray, fps: float = 20.0) -> np.ndarray:
    """[N, T, 147] -> [N]: the root's mean horizontal speed (m/s)."""
    from umcvae.evaluate.root_steps import steps
    return steps(poses).mean(axis=1) * fps


def score(poses: np.ndarray, actions: np.ndarray, names, joints_fn, recognizer, real: dict) -> list[dict]:
    """Per window: accuracy, and per action the ratios to real (limb, steps/swings, root speed)."""
    import torch

    from umcvae.evaluate.dynamics import dynamics, ratios_to_real
    from umcvae.evaluate.recognizer import extract
    from umcvae.train_utils.windows import canonicalize
    out = []
    for a, b in windows_of(poses.shape[1]):
        w = canonicalize(torch.from_numpy(np.ascontiguousarray(poses[:, a:b]))).numpy()
        joints = joints_fn(w)
        logits, _ = extract(recognizer, joints)
        ratios = ratios_to_real(dynamics(joints, actions, names), real["dynamics"])
        speed = root_speed(w)
        for i in np.unique(actions):
            ratios[names[i]]["root_speed"] = float(speed[actions == i].mean() / max(real["root_speed"][names[i]], 1e-9))
        pred = logits.argmax(1)
        hit = pred == actions
        turned = heading(poses[:, :b])[:, -1]
        out.append({"frames": [a, b], "accuracy": float(hit.mean()), "ratios": ratios,
                    "accuracy_by_action": {names[i]: float(hit[actions == i].mean()) for i in np.unique(actions)},
                    "read_as": {names[i]: read_as(pred[actions == i], names) for i in np.unique(actions)},
                    "heading_deg": {names[i]: round(float(np.median(turned[actions == i])), 1) for i in np.unique(actions)}})
    return out


def heading(poses: np.ndarray) -> np.ndarray:
    """[N, T, 147] -> [N, T]: the root's heading (degrees about the vertical, unwrapped) from frame 0."""
    from umcvae.body.rotation import rot6d_to_matrix_np
    forward = rot6d_to_matrix_np(poses[..., :6])[..., :, 2]
    yaw = np.degrees(np.unwrap(np.arctan2(forward[..., 0], forward[..., 2]), axis=-1))
    return yaw - yaw[:, :1]


def read_as(pred: np.ndarray, names) -> list:
    """The label the recognizer gives a group of windows most often, and its share."""
    counts = np.bincount(pred, minlength=len(names))
    return [names[int(counts.argmax())], round(float(counts.max() / max(len(pred), 1)), 3)]


def real_by_window(real, names, joints_fn, recognizer, frames: int) -> list[dict]:
    """The real test clips on the generated clips' windows: per window and action, the recognizer's
    accuracy over the clips long enough to hold that window, and how many there are. A real clip
    ends where its action ends (a turn after its turn, a raise-up after the raise): what a window
    past the real clips' lengths should be recognised as, the data does not say."""
    import torch

    from umcvae.evaluate.recognizer import extract
    from umcvae.train_utils.windows import canonicalize
    out = []
    for a, b in windows_of(frames):
        clips = [c for c in real.test if int(real.clip_length[c]) >= b]
        row = {"frames": [a, b], "by_action": {}}
        if clips:
            idx = np.stack([real.clip_start[c] + np.arange(a, b) for c in clips])
            w = canonicalize(torch.from_numpy(np.ascontiguousarray(real.frames[idx]))).numpy()
            logits, _ = extract(recognizer, joints_fn(w))
            pred = logits.argmax(1)
            labels = real.action[clips]
            for i in np.unique(labels):
                hit = pred[labels == i] == i
                row["by_action"][names[i]] = {"accuracy": round(float(hit.mean()), 3), "clips": int(hit.size),
                                              "read_as": read_as(pred[labels == i], names)}
        out.append(row)
    return out


def action_table(result: dict) -> str:
    """Markdown: per action and window, the generated clips' accuracy (and what they are read as
    where they are not) beside the real test clips' that reach that window."""
    names, windows = result["names"], result["windows"]
    real = {tuple(r["frames"]): r["by_action"] for r in result.get("real_windows", [])}
    lines = ["| action | " + " | ".join(f"{w['frames'][0]}-{w['frames'][1]}" for w in windows) + " |",
             "|---" * (1 + len(windows)) + "|"]
    for n in names:
        cells = []
        for w in windows:
            acc = w["accuracy_by_action"][n]
            label, share = w.get("read_as", {}).get(n, [n, acc])
            cell = f"{100 * acc:.0f}%" + (f" ({label} {100 * share:.0f}%)" if label != n else "")
            r = real.get(tuple(w["frames"]), {}).get(n)
            cell += f"; real {100 * r['accuracy']:.0f}% of {r['clips']}" if r else "; real: none this long"
            cells.append(cell)
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    turns = [n for n in names if "turn" in n and all("heading_deg" in w for w in windows)]
    if turns:
        lines += ["", "| heading at the window's end (degrees from frame 0, median) | "
                  + " | ".join(str(w["frames"][1]) for w in windows) + " |", "|---" * (1 + len(windows)) + "|"]
        lines += [f"| {n} | " + " | ".join(f"{w['heading_deg'][n]:.0f}" for w in windows) + " |" for n in turns]
    lines += ["", "Per action: the generated clips' accuracy (in brackets what most are read as, where it is "
              "another action), then the real test clips long enough to reach that window; the turns' "
              "heading (a real turn turns about 90 degrees over its clip)."]
    return "\n".join(lines)


def path_checks(poses: np.ndarray, actions: np.ndarray, names, real_steps: dict) -> dict:
    """Per action over the whole clips: the largest one-frame root step over the real p99 and the
    least move along the heading over SPAN frames (cm)."""
    from umcvae.evaluate.root_steps import SPAN, heading_moves, steps
    out = {}
    for i in np.unique(actions):
        m = poses[actions == i]
        ref = real_steps[names[i]]
        out[names[i]] = {"largest_step_cm": round(float(steps(m).max()) * 100, 2),
                         "over_real_p99": round(float(steps(m).max()) * 100 / ref["step_p99_cm"], 2),
                         "least_heading_move_cm": round(float(heading_moves(m, SPAN).min()) * 100, 2)}
    return out


def limb_moves(joints: np.ndarray, limb: str) -> np.ndarray:
    """joints [N, T, 24, 3] -> [N, T - 1]: the largest one-frame move (metres) of the limb's joints
    (umcvae.evaluate.dynamics.LIMBS: "wrists" or "ankles") relative to the pelvis."""
    from umcvae.evaluate.dynamics import LIMBS, limb_steps
    return limb_steps(joints, LIMBS[limb]).max(-1)


def real_limb_moves(real, names, joints_fn) -> dict:
    """Per action, every clip of the dataset: the 99th percentile of limb_moves (cm)."""
    joints = joints_fn(real.frames[None])  # every frame of the dataset in one pass, cut per clip below
    out = {}
    for a, name in enumerate(names):
        clips = np.flatnonzero(real.action == a)
        moves = [limb_moves(joints[:, s:s + n], action_kinds.limb_of(name))[0]
                 for s, n in zip(real.clip_start[clips], real.clip_length[clips])]
        out[name] = float(np.percentile(np.concatenate(moves), 99)) * 100
    return out


def limb_checks(poses: np.ndarray, actions: np.ndarray, names, joints_fn, real_p99_cm: dict) -> dict:
    """Per action over the whole clips: the largest one-frame limb move (cm) and its ratio to the real p99."""
    out = {}
    for i in np.unique(actions):
        largest = float(limb_moves(joints_fn(poses[actions == i]), action_kinds.limb_of(names[i])).max()) * 100
        out[names[i]] = {"largest_limb_move_cm": round(largest, 2),
                         "limb_over_real_p99": round(largest / real_p99_cm[names[i]], 2)}
    return out


def main_table(result: dict) -> str:
    """Markdown: per window the accuracy and, per group of actions, limb speed / real, steps or
    swings per second / real and (locomotion) root speed / real; then the root's path per action."""
    names, groups = result["names"], action_kinds.groups(result["names"])

    def mean(r: dict, members, key: str) -> str:
        vals = [r[a][key] for a in members if key in r.get(a, {})]
        return f"{np.mean(vals):.2f}" if vals else "-"
    head = "| frames | accuracy | " + " | ".join(
        f"{g}: limb / steps or swings / root speed" for g in groups) + " |"
    lines = [head, "|---" * (2 + len(groups)) + "|"]
    for w in result["windows"]:
        r = w["ratios"]
        cells = [f"{mean(r, m, action_kinds.limb_of(m[0]))}"
                 f" / {mean(r, m, 'steps_per_s') if mean(r, m, 'steps_per_s') != '-' else mean(r, m, 'swings_per_s')}"
                 f" / {mean(r, m, 'root_speed')}" for m in groups.values()]
        lines.append(f"| {w['frames'][0]}-{w['frames'][1]} | {100 * w['accuracy']:.0f}% | " + " | ".join(cells) + " |")
    lines += ["", "| action | largest one-frame root step (cm) | / real p99 | least move along the heading, 4 frames (cm) "
              "| largest one-frame limb move (cm) | / real p99 |", "|---|---|---|---|---|---|"]
    for n in names:
        p, limb = result["path"][n], result.get("limbs", {}).get(n)  # results saved before the limb check: "-"
        moves = f"{limb['largest_limb_move_cm']:.1f} | {limb['limb_over_real_p99']:.2f}" if limb else "- | -"
        lines.append(f"| {n} | {p['largest_step_cm']:.1f} | {p['over_real_p99']:.2f} | {p['least_heading_move_cm']:.1f} | {moves} |")
    if "real_windows" in result:
        lines += ["", action_table(result)]
    p = result["protocol"]
    lines += ["", f"{p['n']} clips of {p['frames']} frames per action (seed {p['seed']}), the page's decoder and foot "
              f"lock; ratios to real test windows. `python -m umcvae.evaluate.long_clips`."]
    return "\n".join(lines)


def plot(result: dict, out_png: str) -> None:
    """Accuracy and limb speed / real by window, one line per group of actions."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    groups = action_kinds.groups(result["names"])
    mids = [np.mean(w["frames"]) for w in result["windows"]]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.6), dpi=120)
    for g, members in groups.items():
        ax1.plot(mids, [100 * np.mean([w["accuracy_by_action"][a] for a in members]) for w in result["windows"]],
                 marker="o", label=g)
        limb = [np.mean([w["ratios"][a].get("ankles", w["ratios"][a].get("wrists")) for a in members])
                for w in result["windows"]]
        ax2.plot(mids, limb, marker="o", label=g)
    ax1.set(xlabel="window centre (frame, 20 fps)", ylabel="recognizer accuracy %", ylim=(0, 105))
    ax2.axhspan(0.8, 1.2, color="0.9", zorder=0)
    ax2.set(xlabel="window centre (frame, 20 fps)", ylabel="limb speed / real", ylim=(0, 1.6))
    for ax in (ax1, ax2):
        ax.axvline(result.get("train_frames_max", 160), color="0.5", ls=":", lw=1)
        ax.grid(alpha=0.3)
    ax2.legend(fontsize=8, loc="lower left")
    fig.suptitle(f"{result['protocol']['n']} clips of {result['protocol']['frames']} frames per action, as the page "
                 "decodes them (dotted: the longest training window)", fontsize=9)
    fig.tight_layout()
    tmp = out_png + ".tmp.png"
    fig.savefig(tmp)
    plt.close(fig)
    os.replace(tmp, out_png)


def real_reference(real, names, joints_fn, seed: int) -> dict:
    """Real test windows of 64 frames: their dynamics and each action's root speed."""
    from umcvae.evaluate.dynamics import dynamics
    from umcvae.evaluate.windows import real_windows
    clips = real.test
    poses = real_windows(real.frames, real.clip_start, real.clip_length, clips, WINDOW, np.random.default_rng(seed))
    labels = real.action[clips]
    speed = root_speed(poses)
    return {"dynamics": dynamics(joints_fn(poses), labels, names),
            "root_speed": {names[i]: float(speed[labels == i].mean()) for i in np.unique(labels)}}


def write_outputs(result: dict, json_path: str | None, figure: str | None, readme: str | None) -> int:
    table = main_table(result)
    print(table)
    if json_path:
        from umcvae.io_utils import atomic_write_json
        atomic_write_json(json_path, result)
    if figure:
        plot(result, figure)
    if readme:
        from umcvae.evaluate.table import fill_between_markers
        try:
            fill_between_markers(readme, table, *README_MARKERS)
        except ValueError as e:
            print(f"error: {readme}: {e}", file=sys.stderr)
            return 2
    return 0


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--models", default="public/models")
    p.add_argument("--recognizer", default="export/checkpoints/recognizer_bandai10.pt")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--frames", type=int, default=300)
    p.add_argument("--n", type=int, default=24, help="clips per action")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--json", default=None, help="write the result here")
    p.add_argument("--figure", default=None, help="write the figure (PNG) here")
    p.add_argument("--readme", default=None, help="a Markdown file with <!-- long-clips:start/end --> markers to fill")
    p.add_argument("--render", default=None, help="a saved result (--json) to write the table from, no decoding")
    a = p.parse_args(argv)
    if a.render:
        try:
            with open(a.render) as f:
                result = json.load(f)
            main_table(result)
        except (OSError, ValueError, KeyError, TypeError) as e:
            print(f"error: {a.render}: not a long-clips result ({type(e).__name__}: {e})", file=sys.stderr)
            return 2
        return write_outputs(result, None, a.figure, a.readme)
    if a.frames < WINDOW or a.n < 1:
        p.error(f"--frames must be >= {WINDOW} and --n >= 1")
    for path in (a.recognizer, a.data, os.path.join(a.models, "manifest.json")):
        if not os.path.exists(path):
            print(f"error: {path}: no such file", file=sys.stderr)
            return 2
    import torch

    from umcvae.evaluate.generators import OnnxGenerator, PageMotion
    from umcvae.evaluate.recognizer import load_recognizer
    from umcvae.evaluate.root_steps import real_root_steps
    from umcvae.motion_joints import JointsFromPoses
    torch.set_num_threads(a.threads)
    gen = OnnxGenerator(a.models, threads=a.threads)
    names = [x["name"] for x in gen.manifest["actions"]]
    recognizer, _ = load_recognizer(a.recognizer)
    joints_fn = JointsFromPoses(os.path.join(a.models, gen.manifest["body"]["file"]))
    steps = gen.manifest.get("motion_steps", [])
    page = PageMotion(gen, joints_fn, steps, gen.manifest["fps"])
    from umcvae.evaluate.data import load_real
    real_data, _ = load_real(a.data)  # read once: the reference windows and the per-window real clips
    real = real_reference(real_data, names, joints_fn, a.seed + 1)
    actions = np.repeat(np.arange(len(names)), a.n)
    poses = page.generate(actions, a.frames, np.random.default_rng(a.seed))
    result = {"protocol": {"frames": a.frames, "n": a.n, "seed": a.seed, "models": a.models,
                           "decoder_sha256": gen.manifest["files"][gen.manifest["decoder"]["file"]]["sha256"],
                           "motion_steps": [step["name"] for step in steps]},
              "names": names, "train_frames_max": gen.manifest["decoder"].get("train_lengths", [WINDOW, WINDOW])[1],
              "windows": score(poses, actions, names, joints_fn, recognizer, real),
              "path": path_checks(poses, actions, names, real_root_steps(a.data)),
              "limbs": limb_checks(poses, actions, names, joints_fn, real_limb_moves(real_data, names, joints_fn)),
              "real_windows": real_by_window(real_data, names, joints_fn, recognizer, a.frames),
              "real_root_speed": real["root_speed"]}
    return write_outputs(result, a.json, a.figure, a.readme)


if __name__ == "__main__":
    sys.exit(main())
