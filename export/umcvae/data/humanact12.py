"""HumanAct12 (ACTOR's humanact12poses.pkl) -> the project's dataset file.

    python -m umcvae.data.humanact12 humanact12poses.pkl [--out data/humanact12.npz]
                                     [--src-fps 20] [--fps 20] [--y-up]

Input layout (ACTOR): a pickled dict with
  poses    list of [T, 72] SMPL axis-angle (radians): 24 joints x 3, joint 0 = global orient
  joints3D list of [T, 24, 3] SMPL joint positions (metres)
  y        list of int labels 0..11 (HumanAct12's coarse actions, HUMANACT12_ACTIONS)

SMPL's axis-angle already IS the representation here: local rotations relative to a T-pose
rest with world-aligned joint frames, so joints 1..23 are copied as they are. Assumptions:
  * world axes: ACTOR's HumanAct12 is Y-down with Z pointing away from the body's front
    (ACTOR's renderer turns it 180 degrees about X before drawing). By default the global
    orientation and the pelvis track are turned by that same Rx(180) to get Y up; pass --y-up
    for files already Y up, +Z forward.
  * the body's own frame is SMPL's (+X left, +Y up, +Z forward), as in the Bandai sets.
  * no floor is known: translation Y is relative to frame 0's pelvis height (0 = as tall as
    at the start), not to a rest height.
  * 20 fps (ACTOR's sampling); change with --src-fps.
Translation is scaled by target leg / SMPL-neutral leg (umcvae.data.target_body).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from umcvae.cli import command
from umcvae.data.mirror import mirror_action_table
from umcvae.data.prepare import write_npz_atomic
from umcvae.data.retarget import canonicalize, pack_frames, resample_linear, resample_rotations
from umcvae.data.split import stratified_split
from umcvae.safe_pickle import load_array_pickle
from umcvae.data.target_body import DEFAULT_BODY_PATH, DEFAULT_REST_JOINTS, TargetBody, \
    load_target_body
from umcvae.skeleton import DEFAULT_FPS, NUM_JOINTS

HUMANACT12_ACTIONS = ("warm_up", "walk", "run", "jump", "drink", "lift_dumbbell", "sit", "eat",
                      "turn_steering_wheel", "phone", "boxing", "throw")
_FLIP = np.diag([1.0, -1.0, -1.0])  # Rx(180): Y-down/Z-back -> Y-up/Z-forward


def convert_clip(poses: np.ndarray, joints: np.ndarray, y_down: bool, src_fps: float,
                 dst_fps: float, scale: float) -> np.ndarray:
    """One clip: poses [T, 72] axis-angle, joints [T, 24, 3] metres -> frames [T', 147]."""
    poses = np.asarray(poses, np.float64)
    joints = np.asarray(joints, np.float64)
    if poses.ndim != 2 or poses.shape[1] != NUM_JOINTS * 3:
        raise ValueError(f"poses must be [T, 72], found {list(poses.shape)}")
    if joints.shape != (len(poses), NUM_JOINTS, 3):
        raise ValueError(f"joints3D must be [{len(poses)}, 24, 3], found {list(joints.shape)}")
    T = len(poses)
    local = Rotation.from_rotvec(poses.reshape(-1, 3)).as_matrix().reshape(T, NUM_JOINTS, 3, 3)
    root = joints[:, 0].copy()
    if y_down:
        local[:, 0] = _FLIP @ local[:, 0]
        root = root @ _FLIP.T
    local, root, _, _ = canonicalize(local, root)
    root[:, 1] -= root[0, 1]
    local = resample_rotations(local, src_fps, dst_fps)
    root = resample_linear(root, src_fps, dst_fps)
    return pack_frames(local, root * scale)


def load_pickle(path) -> dict:
    """The pickle's dict, checked for ACTOR's keys."""
    data = load_array_pickle(path, "ACTOR's humanact12poses.pkl (a dict of arrays)")
    if not isinstance(data, dict) or not all(k in data for k in ("poses", "joints3D", "y")):
        keys = list(data) if isinstance(data, dict) else type(data).__name__
        raise ValueError(f"{path}: expected a dict with keys poses, joints3D, y; found {keys}")
    if not len(data["poses"]) == len(data["joints3D"]) == len(data["y"]):
        raise ValueError(f"{path}: poses, joints3D and y have different lengths")
    return data


def convert(path, y_down: bool = True, src_fps: float = 20.0, dst_fps: float = DEFAULT_FPS,
            target: TargetBody | None = None) -> dict:
    """The dataset file's arrays (docs/architecture.md) for a humanact12poses.pkl."""
    data = load_pickle(path)
    target = target or load_target_body(DEFAULT_BODY_PATH)
    scale = target.leg_length() / TargetBody(DEFAULT_REST_JOINTS, "smpl").leg_length()
    frames, names, labels = [], [], []
    for k, (p, j, y) in enumerate(zip(data["poses"], data["joints3D"], data["y"])):
        y = int(y)
        if not 0 <= y < len(HUMANACT12_ACTIONS):
            raise ValueError(f"{path}: clip {k} has label {y}, expected 0..11")
        try:
            frames.append(convert_clip(p, j, y_down, src_fps, dst_fps, scale))
        except ValueError as e:
            raise ValueError(f"{path}: clip {k}: {e}") from None
        names.append(f"humanact12_{k:04d}")
        labels.append(y)
    lengths = np.array([len(f) for f in frames], np.int64)
    labels = np.array(labels, np.int64)
    return dict(
        frames=np.concatenate(frames).astype(np.float32), clip_length=lengths,
        clip_start=np.concatenate(([0], np.cumsum(lengths)[:-1])).astype(np.int64),
        action=labels, style=np.zeros(len(labels), np.int64),
        action_names=np.array(HUMANACT12_ACTIONS), style_names=np.array(["none"]),
        clip_name=np.array(names), split=stratified_split(names, labels.tolist(), [0] * len(names)),
        fps=np.array(dst_fps, np.float64), translation_scale=np.array(scale, np.float64),
        mirror_action=mirror_action_table(HUMANACT12_ACTIONS),
    )


@command
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m umcvae.data.humanact12", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("pickle", type=Path)
    ap.add_argument("--out", type=Path, default=Path("data/humanact12.npz"))
    ap.add_argument("--src-fps", type=float, default=20.0)
    ap.add_argument("--fps", type=float, default=float(DEFAULT_FPS))
    ap.add_argument("--y-up", action="store_true", help="the file is already Y up, +Z forward")
    args = ap.parse_args(argv)
    if not args.pickle.is_file():
        print(f"error: {args.pickle}: no such file, expected ACTOR's humanact12poses.pkl, see "
              f"https://github.com/Mathux/ACTOR", file=sys.stderr)
        return 2
    arrays = convert(args.pickle, not args.y_up, args.src_fps, args.fps)
    write_npz_atomic(args.out, **arrays)
    print(f"wrote {args.out}: {len(arrays['clip_start'])} clips, {len(arrays['frames'])} frames")
    return 0


if __name__ == "__main__":
    sys.exit(main())
