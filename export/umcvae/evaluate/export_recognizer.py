"""The evaluation's action recognizer for the page (public/models/recognizer/, web/studio/verdict.ts).

    python -m umcvae.evaluate.export_recognizer [--recognizer export/checkpoints/recognizer_bandai10.pt]
        [--data data/bandai10.npz] [--body public/models/body.glb] [--out public/models/recognizer]

recognizer.onnx: poses [B, T, 147] in the page's layout -> probs [B, classes] (softmax of the
logits) and features [B, 30], through the same forward kinematics (the shipped body's rest
skeleton, root translation added: umcvae.motion_joints) and the same GRU the evaluation scores
every sample with (umcvae.evaluate.protocol.features_of); B and T dynamic, opset 17, canonical
bytes, checked against torch on real windows.
windows.bin: float16 [N, 30], the features of one window per training clip (its middle WINDOW
frames, X/Z translation from its first frame, as the evaluation cuts real windows), so the page
finds a sample's nearest training clip. recognizer.json: the classes, the windows' clip names and
starts (windows.clips, windows.starts), and the typical real-to-real distance: each test clip's window to its nearest training
window (median, 5th and 95th percentiles), the scale a sample's nearest distance is read against.
Re-running gives identical bytes.
"""
import argparse
import json
import os
import sys

import numpy as np
import torch
from torch import nn

from umcvae.body.lbs import forward_kinematics, pose147_to_rotmats
from umcvae.cli import command
from umcvae.evaluate.recognizer import ActionRecognizer, extract, load_recognizer
from umcvae.io_utils import atomic_write_bytes, atomic_write_json, sha256_file
from umcvae.skeleton import POSE_CHANNELS, SMPL_PARENTS, TRANSLATION_SLICE

SCHEMA = "umcvae-recognizer/1"
ONNX_FILE = "recognizer.onnx"
WINDOWS_FILE = "windows.bin"
META_FILE = "recognizer.json"
WINDOW = 64  # the evaluation's window (umcvae.evaluate, --length)
PARITY_TOL = 1e-4


class PoseRecognizer(nn.Module):
    """poses [B, T, 147] -> (softmax probabilities, features): forward kinematics, then the recognizer."""

    def __init__(self, recognizer: ActionRecognizer, rest_joints: np.ndarray):
        super().__init__()
        self.recognizer = recognizer
        self.register_buffer("rest", torch.as_tensor(rest_joints, dtype=torch.float32))

    def forward(self, poses: torch.Tensor):
        b, t = poses.shape[0], poses.shape[1]
        rot, trans = pose147_to_rotmats(poses.reshape(-1, POSE_CHANNELS))
        _, joints = forward_kinematics(rot, self.rest.expand(rot.shape[0], -1, -1), SMPL_PARENTS)
        joints = (joints + trans[:, None, :]).reshape(b, t, -1)
        logits, features = self.recognizer(joints)
        return torch.softmax(logits, -1), features


def onnx_bytes(model: PoseRecognizer) -> bytes:
    import onnx
    import tempfile
    model.eval()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, ONNX_FILE)
        torch.onnx.export(model, (torch.zeros(2, WINDOW, POSE_CHANNELS),), path, dynamo=False, opset_version=17,
                          input_names=["poses"], output_names=["probs", "features"],
                          dynamic_axes={"poses": {0: "B", 1: "T"}, "probs": {0: "B"}, "features": {0: "B"}})
        graph = onnx.load(path)
    graph.producer_version = ""
    graph.doc_string = "UM-CVAE evaluation recognizer: forward kinematics + Action2Motion's GRU"
    onnx.checker.check_model(graph)
    return graph.SerializeToString(deterministic=True)


def middle_window(frames: np.ndarray, length: int = WINDOW) -> tuple[np.ndarray, int]:
    """The middle `length` frames of a clip (its last frame repeated where it is shorter), X/Z
    translation from the window's first frame -> (window, start)."""
    start = max(0, (len(frames) - length) // 2)
    idx = np.minimum(start + np.arange(length), len(frames) - 1)
    w = frames[idx].astype(np.float32)
    xz = [TRANSLATION_SLICE.start, TRANSLATION_SLICE.start + 2]
    w[:, xz] -= w[:1, xz]
    return w, start


def windows_of(ds, split: str) -> tuple[np.ndarray, list[dict]]:
    rows, info = [], []
    for i in ds.clips(split):
        w, start = middle_window(ds.clip(int(i)))
        rows.append(w)
        info.append({"clip": os.path.splitext(str(ds.clip_name[i]))[0], "start": start})
    return np.stack(rows), info


def nearest(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each row of a, (index, distance) of its nearest row of b (Euclidean)."""
    d2 = (a * a).sum(1)[:, None] - 2 * a @ b.T + (b * b).sum(1)[None, :]
    idx = d2.argmin(1)
    return idx, np.sqrt(np.maximum(d2[np.arange(len(a)), idx], 0))


def check_parity(model: PoseRecognizer, data: bytes, poses: np.ndarray) -> float:
    import onnxruntime as ort
    session = ort.InferenceSession(data, providers=["CPUExecutionProvider"])
    worst = 0.0
    for batch, frames in ((1, 60), (4, 40), (3, 120)):
        x = poses[:batch, :frames] if frames <= poses.shape[1] else np.concatenate([poses[:batch]] * 2, 1)[:, :frames]
        with torch.no_grad():
            want = [t.numpy() for t in model(torch.as_tensor(x))]
        got = session.run(None, {"poses": np.ascontiguousarray(x, dtype=np.float32)})
        worst = max(worst, *(float(np.abs(g - w).max()) for g, w in zip(got, want)))
    if worst > PARITY_TOL:
        raise ValueError(f"recognizer.onnx differs from torch by {worst:.2e} (tolerance {PARITY_TOL:.0e})")
    return worst


def write_recognizer(recognizer_path: str, data: str, body: str, out: str) -> dict:
    from umcvae.body.asset import load_body
    from umcvae.data.dataset import load_dataset
    recognizer, blob = load_recognizer(recognizer_path)
    ds = load_dataset(data)
    if recognizer.config.num_classes != ds.num_actions:
        raise ValueError(f"{recognizer_path}: {recognizer.config.num_classes} classes, {data} has {ds.num_actions} actions")
    model = PoseRecognizer(recognizer, np.asarray(load_body(body).joints_rest, dtype=np.float32)).eval()
    graph = onnx_bytes(model)
    train, train_info = windows_of(ds, "train")
    test, _ = windows_of(ds, "test")
    with torch.no_grad():
        train_feat = model(torch.as_tensor(train))[1].double().numpy()
        test_feat = model(torch.as_tensor(test))[1].double().numpy()
    # the features as the evaluation extracts them (joints through umcvae.motion_joints, then extract)
    from umcvae.motion_joints import JointsFromPoses
    _, eval_feat = extract(recognizer, JointsFromPoses(body)(test[:8]))
    same = float(np.abs(eval_feat - test_feat[:8]).max())
    if same > PARITY_TOL:
        raise ValueError(f"the graph's features differ from the evaluation's by {same:.2e}")
    parity = check_parity(model, graph, test[:8])
    stored = train_feat.astype("<f2")
    _, dist = nearest(test_feat, stored.astype(np.float64))
    os.makedirs(out, exist_ok=True)
    atomic_write_bytes(os.path.join(out, ONNX_FILE), graph)
    atomic_write_bytes(os.path.join(out, WINDOWS_FILE), stored.tobytes(order="C"))
    files = {f: {"bytes": os.path.getsize(os.path.join(out, f)), "sha256": sha256_file(os.path.join(out, f))}
             for f in (ONNX_FILE, WINDOWS_FILE)}
    meta = {
        "schema": SCHEMA, "fps": int(ds.fps), "channels": POSE_CHANNELS, "window": WINDOW,
        "classes": [str(a) for a in ds.action_names], "feature_dim": recognizer.config.feature_dim,
        "recognizer_sha256": sha256_file(recognizer_path), "data": os.path.basename(data),
        "windows": {"split": "train", "count": len(train_info), "dtype": "float16",
                    "clips": [w["clip"] for w in train_info], "starts": [w["start"] for w in train_info]},
        "real_to_real": {"what": "each test clip's middle window to its nearest training window, in feature space",
                         "median": round(float(np.median(dist)), 4), "p05": round(float(np.percentile(dist, 5)), 4),
                         "p95": round(float(np.percentile(dist, 95)), 4), "test_windows": len(dist)},
        "parity_max_abs": parity, "license": "CC BY-NC 4.0 (trained on, and naming clips of, the Bandai Namco Research Motion Dataset)",
        "files": files,
    }
    atomic_write_json(os.path.join(out, META_FILE), meta)
    return {"classes": len(meta["classes"]), "windows": len(train_info), "real_to_real": meta["real_to_real"],
            "parity_max_abs": parity, "bytes": {f: v["bytes"] for f, v in files.items()}}


@command
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description="export the evaluation's recognizer and its training windows for the page")
    p.add_argument("--recognizer", default="export/checkpoints/recognizer_bandai10.pt")
    p.add_argument("--data", default="data/bandai10.npz")
    p.add_argument("--body", default="public/models/body.glb")
    p.add_argument("--out", default="public/models/recognizer")
    args = p.parse_args(argv)
    print(json.dumps(write_recognizer(args.recognizer, args.data, args.body, args.out)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
