"""Filmstrips of generated motions: z ~ N(0, I) modulated by random FiLM-bank entries of an action.

    python -m umcvae.sample --action walk --n 4 --out docs/samples/walk.png
    python -m umcvae.sample --all --out-dir docs/samples          (one image per action)
    python -m umcvae.sample --sequence walk:60,wave-right-hand:60,run:40 --out docs/samples/sequence.png
                                                                   (one pass with a FiLM schedule)

Each row is one sample; the columns are evenly spaced frames, skeletons from the body's forward
kinematics in a three-quarter view, each panel centred on the pelvis (the row's label gives the
distance the root travelled, for the hand actions the swings per second). Left limbs blue, right
limbs red. The hand actions (waves, raise-ups)
get a last panel per row with both wrists over every frame (swings per second:
umcvae.evaluate.dynamics.wrist_swings): a filmstrip's spaced frames alias a 2 Hz wave. The motions
are decoded as the page decodes them (one pass on one clock t = 0..T-1) and go through its motion
steps (umcvae.motion.run: seam smoothing, foot lock), the foot lock off with
--no-foot-lock.
"""
from __future__ import annotations

import argparse
import os
import sys

import numpy as np
import torch

from umcvae.bank import load_bank
from umcvae.cli import command
from umcvae.data.action_kinds import limb_of
from umcvae.evaluate.dynamics import wrist_swings
from umcvae.model import length_tensor, model_from_checkpoint
from umcvae.skeleton import SMPL_JOINTS, SMPL_PARENTS
from umcvae.train_utils.config import repo_path


def generate(model, bank: dict, action: int, n: int, frames: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """-> (motions [n, frames, 147], bank rows used [n])."""
    rows = np.flatnonzero(bank["action"] == action)
    if len(rows) == 0:
        raise ValueError(f"the FiLM bank has no entry of action {action}")
    rng = np.random.default_rng(seed)
    pick = rng.choice(rows, size=n, replace=len(rows) < n)
    film = torch.as_tensor(bank["film"][pick], dtype=torch.float32)
    d = model.cfg.latent_dim
    z = torch.randn(n, d, generator=torch.Generator().manual_seed(seed))
    with torch.no_grad():
        motion = model.decoder(z, film[:, :d], film[:, d:], length_tensor(frames))
    return motion.numpy(), pick


def _side(name: str) -> str:
    return "#1f5fbf" if name.startswith("left") else "#c8322d" if name.startswith("right") else "#222222"


def limb_traces(joints: np.ndarray, limb: str = "wrist") -> np.ndarray:
    """joints [n, T, 24, 3] -> [n, 2, T]: each wrist's (or ankle's) position relative to the pelvis
    along the axis it moves most on (its first principal axis), centred, in cm; the left one first.
    A wave or a stride is a sine here, a held hand a flat line: evenly spaced frames cannot show a
    2 Hz swing."""
    rel = joints[:, :, [SMPL_JOINTS.index(f"left_{limb}"), SMPL_JOINTS.index(f"right_{limb}")]] - joints[:, :, :1]
    out = np.zeros((rel.shape[0], 2, rel.shape[1]))
    for i in range(rel.shape[0]):
        for w in range(2):
            x = rel[i, :, w] - rel[i, :, w].mean(0)
            axis = np.linalg.svd(x, full_matrices=False)[2][0]
            axis = axis * np.sign(axis[np.argmax(np.abs(axis))])  # a stable sign for the plot
            out[i, w] = 100.0 * (x @ axis)
    return out


def draw_filmstrip(joints: np.ndarray, out: str, title: str, row_labels: list, columns: int = 8,
                   column_labels=None, traces: np.ndarray | None = None, limb: str = "wrist") -> None:
    """joints [n, T, 24, 3] -> PNG with n rows x `columns` panels; column_labels(frame) -> the
    caption above a column (default "frame N"); traces [n, 2, T] (limb_traces of `limb`) add a
    panel per row with the two wrists or ankles over every frame."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n, t = joints.shape[:2]
    cols = np.linspace(0, t - 1, columns).round().astype(int)
    az = np.deg2rad(35.0)  # three-quarter view: the camera sits front-left of the body
    extra = 0 if traces is None else 1
    fig, axes = plt.subplots(n, columns + extra, figsize=(1.45 * columns + 3.2 * extra, 2.3 * n), squeeze=False,
                             gridspec_kw={"width_ratios": [1.0] * columns + [2.6] * extra})
    if traces is not None:
        span = max(5.0, float(np.abs(traces).max()) * 1.1)
        for r in range(n):
            ax = axes[r, columns]
            for w, (name, color) in enumerate(((f"left {limb}", "#1f5fbf"), (f"right {limb}", "#c8322d"))):
                ax.plot(np.arange(t), traces[r, w], color=color, lw=1.4, label=name)
            ax.set_ylim(-span, span)
            ax.set_xlim(0, t - 1)
            ax.tick_params(labelsize=6)
            ax.set_ylabel("cm", fontsize=6)
            if r == 0:
                ax.set_title(f"{limb}s, every frame (along\neach one's main axis)", fontsize=8)
                ax.legend(fontsize=6, loc="upper right")
            if r == n - 1:
                ax.set_xlabel("frame", fontsize=7)
    for r in range(n):
        for c, f in enumerate(cols):
            ax = axes[r, c]
            p = joints[r, f] - joints[r, f, 0] * np.array([1.0, 0.0, 1.0])  # centre on pelvis X/Z
            u = p[:, 0] * np.cos(az) + p[:, 2] * np.sin(az)
            v = p[:, 1]
            for j, parent in enumerate(SMPL_PARENTS):
                if parent >= 0:
                    ax.plot([u[j], u[parent]], [v[j], v[parent]], color=_side(SMPL_JOINTS[j]), lw=2)
            ax.scatter(u[15], v[15], s=30, color="#222222")  # head
            ax.axhline(0.0, color="#999999", lw=0.8)
            ax.set_xlim(-0.9, 0.9)
            ax.set_ylim(-0.05, 2.1)
            ax.set_aspect("equal")
            ax.set_xticks([])
            ax.set_yticks([])
            for s in ax.spines.values():
                s.set_visible(False)
            if r == 0:
                ax.set_title(column_labels(int(f)) if column_labels else f"frame {f}", fontsize=8)
        axes[r, 0].set_ylabel(row_labels[r], fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=90)
    plt.close(fig)
    os.replace(tmp, out)


def page_motion(motion: np.ndarray, body: str, foot_lock: bool, segments=None) -> tuple[np.ndarray, np.ndarray]:
    """(motion, joints) after the page's motion steps (umcvae.motion.run, the steps the export
    writes), the foot lock off when foot_lock is False; segments: a sequence's segment lengths."""
    from umcvae.motion import MOTION_STEPS, MotionRequest, run
    from umcvae.motion_joints import JointsFromPoses
    request = MotionRequest(segments=None if segments is None else tuple(segments), foot_lock=foot_lock)
    return run(motion, request, MOTION_STEPS, JointsFromPoses(repo_path(body)))


def render_action(model, bank, action_name: str, n: int, frames: int, seed: int, out: str, body: str,
                  foot_lock: bool = True) -> None:
    names = [str(a) for a in bank["action_names"]]
    if action_name not in names:
        raise ValueError(f"unknown action {action_name!r}; actions: {names}")
    a = names.index(action_name)
    motion, rows = generate(model, bank, a, n, frames, seed)
    _, joints = page_motion(motion, body, foot_lock)
    styles = [str(s) for s in bank["style_names"]]
    hands = limb_of(action_name) == "wrists"  # the actions scored by their wrists (umcvae.data.action_kinds)
    swings = wrist_swings(joints) if hands else None
    labels = []
    for i, row in enumerate(rows):
        travel = np.linalg.norm(joints[i, -1, 0, [0, 2]] - joints[i, 0, 0, [0, 2]])
        style = styles[bank["style"][row]] if bank["style"][row] >= 0 else "-"
        measure = f"{swings[i]:.1f} swings/s" if hands else f"root moved {travel:.2f} m"
        labels.append(f"bank #{row} ({style})\n{measure}")
    draw_filmstrip(joints, out, f"UM-CVAE: '{action_name}', {n} samples of {frames} frames (seed {seed})", labels,
                   traces=limb_traces(joints, "wrist" if hands else "ankle"), limb="wrist" if hands else "ankle")


def parse_segments(text: str, names: list) -> list[tuple[str, int]]:
    """"<action>:<frames>,..." -> [(action, frames), ...] (the page's #seq grammar without styles)."""
    out = []
    for k, item in enumerate(text.split(",")):
        name, _, frames = item.partition(":")
        if name not in names:
            raise ValueError(f"--sequence segment {k + 1} {item!r}: unknown action {name!r}; actions: {names}")
        if not frames.isdigit() or not 20 <= int(frames) <= 200:
            raise ValueError(f"--sequence segment {k + 1} {item!r}: expected action:frames with 20-200 frames")
        out.append((name, int(frames)))
    return out


def render_sequence(model, bank, text: str, n: int, transition: int, seed: int, out: str, body: str,
                    foot_lock: bool = True) -> None:
    """n samples of one sequence, each decoded in one pass with the per-frame FiLM schedule
    (umcvae.schedule: linear transitions of `transition` frames, as the page's default) on one
    clock, then the page's motion steps (umcvae.motion.run), one random bank entry per segment and
    one z per sample: what the page decodes."""
    from umcvae.schedule import schedule
    names = [str(a) for a in bank["action_names"]]
    segments = parse_segments(text, names)
    frames = [f for _, f in segments]
    rng = np.random.default_rng(seed)
    d = model.cfg.latent_dim
    z = torch.randn(n, d, generator=torch.Generator().manual_seed(seed))
    rows = []
    for _ in range(n):
        rows.append(np.asarray(bank["film"][[rng.choice(np.flatnonzero(bank["action"] == names.index(a)))
                                             for a, _ in segments]], dtype=np.float32))
    rows = np.stack(rows)
    film = torch.from_numpy(np.stack([schedule(r, frames, transition, "linear") for r in rows]))
    with torch.no_grad():
        motion = model.decoder(z, film[..., :d], film[..., d:], None).numpy()
    _, joints = page_motion(motion, body, foot_lock, frames)
    starts = np.cumsum([0] + frames)
    segment_of = lambda f: segments[int(np.searchsorted(starts, f, side="right")) - 1][0]  # noqa: E731
    labels = [f"sample {i + 1}\nroot moved {np.linalg.norm(joints[i, -1, 0, [0, 2]] - joints[i, 0, 0, [0, 2]]):.2f} m"
              for i in range(n)]
    draw_filmstrip(joints, out, f"UM-CVAE: the sequence {text} ({transition}-frame transitions, one pass, seams smoothed, seed {seed})",
                   labels, columns=12, column_labels=lambda f: f"{f}: {segment_of(f)}")


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--checkpoint", default="export/checkpoints/umcvae_bandai10.pt")
    p.add_argument("--bank", default="export/checkpoints/film_bank_bandai10.npz")
    p.add_argument("--body", default="public/models/body.glb")
    p.add_argument("--action", help="action name, e.g. walk")
    p.add_argument("--all", action="store_true", help="one image per action into --out-dir")
    p.add_argument("--sequence", help="action:frames,... decoded in one pass (with --out)")
    p.add_argument("--transition", type=int, default=12, help="with --sequence: transition frames (0-30)")
    p.add_argument("--out", help="PNG path (with --action)")
    p.add_argument("--out-dir", default="docs/samples")
    p.add_argument("--n", type=int, default=4)
    p.add_argument("--frames", type=int, default=64)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-foot-lock", dest="foot_lock", action="store_false",
                   help="the page's motion with its foot lock off (umcvae.motion.foot_lock)")
    args = p.parse_args(argv)
    if not (16 <= args.frames <= 200) or args.n < 1:
        p.error("--frames must be in [16, 200] and --n >= 1")
    if not args.all and not ((args.action or args.sequence) and args.out):
        p.error("give --action and --out, --sequence and --out, or --all")
    if not 0 <= args.transition <= 30:
        p.error("--transition must be in [0, 30]")
    for path in (args.checkpoint, args.bank):
        if not os.path.exists(path):
            print(f"error: {path}: no such file (python -m umcvae.train, then python -m umcvae.bank)", file=sys.stderr)
            return 2
    model, _ = model_from_checkpoint(args.checkpoint)
    bank = load_bank(args.bank)
    try:
        if args.all:
            for name in bank["action_names"]:
                render_action(model, bank, str(name), args.n, args.frames, args.seed,
                              os.path.join(args.out_dir, f"{name}.png"), args.body, args.foot_lock)
        elif args.sequence:
            render_sequence(model, bank, args.sequence, args.n, args.transition, args.seed, args.out, args.body,
                            args.foot_lock)
        else:
            render_action(model, bank, args.action, args.n, args.frames, args.seed, args.out, args.body, args.foot_lock)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
