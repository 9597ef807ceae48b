"""Side-by-side picture of source and retargeted skeletons, for a human to check the retarget.

    python -m umcvae.data.preview CLIP.bvh [CLIP2.bvh ...] --out docs/retarget.png [--frames 4]

One row per clip; for each of a few frames, the source BVH skeleton (left, its own bone lengths)
and the retargeted SMPL-24 pose on the target body's rest skeleton (right, from the stored 6D
frames). Both in canonical space (heading +Z in frame 0), metres, seen from the front (the body faces the viewer);
the body's left side is blue, its right side red.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from umcvae.cli import command  # noqa: E402
from umcvae.data.bvh import forward_kinematics, read_bvh  # noqa: E402
from umcvae.data.joint_maps import BANDAI  # noqa: E402
from umcvae.data.retarget import (build_skeleton_retarget, canonicalize,  # noqa: E402
                                  retarget_clip, retarget_rotations, unpack_frames)
from umcvae.data.target_body import DEFAULT_BODY_PATH, load_target_body  # noqa: E402
from umcvae.skeleton import DEFAULT_FPS, SMPL_JOINTS, SMPL_PARENTS  # noqa: E402


def target_positions(frames: np.ndarray, rest_joints: np.ndarray) -> np.ndarray:
    """Stored frames [T, 147] -> [T, 24, 3] joint positions on a body with rest_joints (metres)."""
    rot, trans = unpack_frames(frames)
    offsets = rest_joints - rest_joints[list(max(p, 0) for p in SMPL_PARENTS)]
    t = np.broadcast_to(offsets, (len(frames), 24, 3)).copy()
    t[:, 0] = trans + np.array([0.0, rest_joints[0, 1], 0.0])  # Y is relative to rest pelvis
    return forward_kinematics(SMPL_PARENTS, rot, t)[1]


def _side_colour(name: str) -> str:
    n = name.lower()
    if n.startswith("left") or n.endswith("_l"):
        return "tab:blue"
    if n.startswith("right") or n.endswith("_r"):
        return "tab:red"
    return "0.3"


def _draw(ax, pos, parents, names, title, root=0):
    """Bones below joint `root` (the source's joint_Root above Hips is a floor marker, not a
    bone), centred on the root's XZ."""
    centre = np.array([pos[root, 0], 0.0, pos[root, 2]])
    p = pos - centre
    below = {root}
    for j, par in enumerate(parents):
        if par in below:
            below.add(j)
    for j, par in enumerate(parents):
        if j != root and j in below:
            seg = p[[par, j]]
            # matplotlib's 3D "up" is its z: plot (x, z, y) so that Y is up; -x keeps the
            # figure un-mirrored when seen from the front (+Z looks at the viewer).
            ax.plot(-seg[:, 0], seg[:, 2], seg[:, 1], color=_side_colour(names[j]), lw=2)
    keep = sorted(below)
    ax.scatter(-p[keep, 0], p[keep, 2], p[keep, 1], s=4, color="k")
    ax.set_xlim(-0.5, 0.5), ax.set_ylim(-0.5, 0.5), ax.set_zlim(0.0, 1.9)
    ax.set_box_aspect((1, 1, 1.9), zoom=1.15)
    ax.view_init(elev=10, azim=60)  # from the front-left: +Z (forward) faces the viewer
    ax.set_xticks([]), ax.set_yticks([]), ax.set_zticks([])
    ax.set_title(title, fontsize=8)


def render(clips, out: Path, n_frames: int = 4, fps: float = DEFAULT_FPS, body=DEFAULT_BODY_PATH):
    target = load_target_body(body)
    fig = plt.figure(figsize=(1.9 * 2 * n_frames, 3.0 * len(clips)))
    for row, path in enumerate(clips):
        motion = read_bvh(path)
        skel = build_skeleton_retarget(motion, BANDAI, target)
        frames = retarget_clip(skel, motion, fps).frames
        # Source positions in the same canonical space (metres, unscaled).
        local, _, root, pos = retarget_rotations(skel, motion)
        _, _, ry, origin = canonicalize(local, root)
        src = (pos - origin) @ ry.T * BANDAI.metres
        tgt = target_positions(frames, target.rest_joints)
        picks = np.linspace(0, len(frames) - 1, n_frames).round().astype(int)
        for col, k in enumerate(picks):
            s = min(int(round(k * motion.fps / fps)), motion.num_frames - 1)
            ax = fig.add_subplot(len(clips), 2 * n_frames, row * 2 * n_frames + 2 * col + 1,
                                 projection="3d")
            _draw(ax, src[s], motion.parents, motion.names,
                  f"{Path(path).stem.replace('dataset-2_', '')}\nsource, frame {s}" if col == 0
                  else f"source, frame {s}",
                  root=motion.index(BANDAI.root))
            ax = fig.add_subplot(len(clips), 2 * n_frames, row * 2 * n_frames + 2 * col + 2,
                                 projection="3d")
            _draw(ax, tgt[k], SMPL_PARENTS, SMPL_JOINTS, f"SMPL-24, t = {k / fps:.2f} s")
    fig.suptitle(f"source (left of each pair) vs retargeted on {Path(target.source).name} "
                 f"(right); blue = body's left", fontsize=9)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)


@command
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m umcvae.data.preview", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("clips", nargs="+", type=Path)
    ap.add_argument("--out", type=Path, default=Path("docs/retarget.png"))
    ap.add_argument("--frames", type=int, default=4)
    ap.add_argument("--fps", type=float, default=float(DEFAULT_FPS))
    ap.add_argument("--body", type=Path, default=DEFAULT_BODY_PATH)
    args = ap.parse_args(argv)
    render(args.clips, args.out, args.frames, args.fps, args.body)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
