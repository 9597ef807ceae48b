"""python -m umcvae.body.render [--body public/models/body.glb] [--out docs/body.png]

Front and side views of the body in its rest pose and three test poses (elbows + knees bent 90
degrees, arms raised, walking stride), flat-shaded triangles drawn back to front (painter's
algorithm) with matplotlib: enough to see collapsed joints, tearing or hands/feet left behind.
"""
import argparse
import math
import os

import numpy as np
import torch

from umcvae.body.model import BodyModel
from umcvae.body.rotation import matrix_to_rot6d
from umcvae.cli import command
from umcvae.skeleton import NUM_JOINTS, POSE_CHANNELS, SMPL_JOINTS

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def axis_rotation(axis, degrees):
    """[3,3] rotation about 'x', 'y' or 'z' (right-handed)."""
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    i = "xyz".index(axis)
    m = np.eye(3)
    a, b = [k for k in range(3) if k != i]
    m[a, a], m[a, b], m[b, a], m[b, b] = c, -s, s, c
    if i == 1:  # about y the signs flip: x' = c x + s z
        m[a, b], m[b, a] = s, -s
    return m


def pose_frame(local):
    """{joint name: [3,3] local rotation} -> one 147-channel frame (others identity, no translation)."""
    rot = np.tile(np.eye(3), (NUM_JOINTS, 1, 1))
    for name, m in local.items():
        rot[SMPL_JOINTS.index(name)] = m
    frame = np.zeros(POSE_CHANNELS)
    frame[:NUM_JOINTS * 6] = matrix_to_rot6d(torch.from_numpy(rot)).reshape(-1).numpy()
    return frame


def test_poses():
    """name -> 147-channel frame. Signs: +Z forward, +X the body's left, Y up."""
    r = axis_rotation
    arms_down = {"left_shoulder": r("z", -75), "right_shoulder": r("z", 75)}
    return {
        "rest (T-pose)": pose_frame({}),
        "elbows + knees 90 deg": pose_frame({
            "left_elbow": r("y", -90), "right_elbow": r("y", 90),
            "left_hip": r("x", -60), "right_hip": r("x", -60), "left_knee": r("x", 90), "right_knee": r("x", 90)}),
        "arms raised": pose_frame({"left_shoulder": r("z", 80), "right_shoulder": r("z", -80)}),
        "walking stride": pose_frame({
            "left_hip": r("x", -30), "right_hip": r("x", 20), "left_knee": r("x", 10), "right_knee": r("x", 35),
            "left_ankle": r("x", 5), "right_ankle": r("x", -15),
            "left_shoulder": r("x", 25) @ arms_down["left_shoulder"],
            "right_shoulder": r("x", -25) @ arms_down["right_shoulder"],
            "left_elbow": r("y", -20), "right_elbow": r("y", 20)}),
    }


def draw_mesh(ax, vertices, faces, view):
    """Flat-shaded mesh on a 2D axis. view 'front' (camera on +Z) or 'side' (camera on -X)."""
    from matplotlib.collections import PolyCollection
    if view == "front":
        screen, depth = vertices[:, [0, 1]], vertices[:, 2]
    else:
        screen, depth = vertices[:, [2, 1]], -vertices[:, 0]
    tri = vertices[faces]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    to_camera = np.array([0.0, 0.0, 1.0]) if view == "front" else np.array([-1.0, 0.0, 0.0])
    light = to_camera + np.array([0.0, 0.6, 0.0]) + (np.array([0.4, 0, 0]) if view == "front" else [0, 0, 0.4])
    light /= np.linalg.norm(light)
    shade = np.clip(np.abs(n @ light), 0.0, 1.0)  # abs: both sides lit, so inside-out faces still read
    order = np.argsort(depth[faces].mean(1))  # far to near
    base = np.array([0.80, 0.62, 0.52])
    colors = np.clip(base[None] * (0.25 + 0.75 * shade[order, None]), 0, 1)
    ax.add_collection(PolyCollection(screen[faces[order]], facecolors=colors, edgecolors="none",
                                     antialiased=False))
    ax.set_aspect("equal")
    ax.set_xlim(screen[:, 0].min() - 0.05, screen[:, 0].max() + 0.05)
    ax.set_ylim(-0.02, 1.95)
    ax.axis("off")


def render(body_path, out_path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    model = BodyModel(body_path, dtype=torch.float64)
    poses = test_poses()
    frames = torch.from_numpy(np.stack(list(poses.values())))
    with torch.no_grad():
        joints, vertices = model(frames)
    faces = model.faces.numpy()
    fig, axes = plt.subplots(2, len(poses), figsize=(4 * len(poses), 9), dpi=110)
    for k, name in enumerate(poses):
        v = vertices[k].numpy()
        for row, view in enumerate(("front", "side")):
            ax = axes[row, k]
            draw_mesh(ax, v, faces, view)
            j = joints[k].numpy()
            px = j[:, 0] if view == "front" else j[:, 2]
            ax.scatter(px, j[:, 1], s=2, c="k", zorder=3)  # joints: check placement
            ax.set_title(f"{name} ({view})", fontsize=10)
    fig.tight_layout()
    fig.savefig(out_path)
    plt.close(fig)


@command
def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--body", default=os.path.join(REPO, "public/models/body.glb"))
    parser.add_argument("--out", default=os.path.join(REPO, "docs/body.png"))
    args = parser.parse_args(argv)
    render(args.body, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    raise SystemExit(main())
