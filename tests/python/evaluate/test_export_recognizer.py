"""umcvae.evaluate.export_recognizer: the evaluation's recognizer as the page runs it."""
import json
import os

import numpy as np
import pytest
import torch

from umcvae.evaluate.export_recognizer import (META_FILE, ONNX_FILE, WINDOW, WINDOWS_FILE, PoseRecognizer, check_parity,
                                               middle_window, nearest, onnx_bytes)
from umcvae.evaluate.recognizer import ActionRecognizer, RecognizerConfig, extract
from umcvae.io_utils import sha256_file
from umcvae.skeleton import POSE_CHANNELS, TRANSLATION_SLICE

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
OUT = os.path.join(ROOT, "public", "models", "recognizer")
BODY = os.path.join(ROOT, "public", "models", "body.glb")


def poses(b, t, seed=0):
    rng = np.random.default_rng(seed)
    x = np.zeros((b, t, POSE_CHANNELS), dtype=np.float32)
    x[..., :-3] = np.tile([1, 0, 0, 0, 1, 0], 24) + 0.2 * rng.standard_normal((b, t, POSE_CHANNELS - 3))
    x[..., -3:] = 0.1 * rng.standard_normal((b, t, 3))
    return x


def test_the_graph_scores_poses_as_the_evaluation_does():
    from umcvae.body.asset import load_body
    from umcvae.motion_joints import JointsFromPoses
    torch.manual_seed(0)
    rec = ActionRecognizer(RecognizerConfig(num_classes=3, hidden=16, layers=2, feature_dim=5)).eval()
    model = PoseRecognizer(rec, np.asarray(load_body(BODY).joints_rest, dtype=np.float32)).eval()
    x = poses(4, 30)
    logits, feats = extract(rec, JointsFromPoses(BODY)(x))
    with torch.no_grad():
        probs, f = model(torch.as_tensor(x))
    assert np.allclose(f.numpy(), feats, atol=1e-5)
    assert np.allclose(probs.numpy(), torch.softmax(torch.as_tensor(logits), -1).numpy(), atol=1e-5)
    assert check_parity(model, onnx_bytes(model), poses(4, WINDOW, seed=1)) < 1e-4


def test_windows_are_cut_as_the_evaluation_cuts_real_ones():
    clip = np.zeros((100, POSE_CHANNELS), dtype=np.float32)
    clip[:, TRANSLATION_SLICE] = np.arange(100)[:, None]
    w, start = middle_window(clip)
    assert (len(w), start) == (WINDOW, 18)
    assert w[0, TRANSLATION_SLICE].tolist() == [0, 18, 0]  # X/Z from the window's first frame, Y kept
    short, s0 = middle_window(clip[:10])
    assert s0 == 0 and (short[9:] == short[9]).all()  # the last frame repeated
    idx, d = nearest(np.array([[0.0, 0], [3, 4]]), np.array([[0.0, 1], [3, 0]]))
    assert idx.tolist() == [0, 1] and np.allclose(d, [1, 4])


@pytest.mark.skipif(not os.path.exists(os.path.join(OUT, META_FILE)), reason="public/models/recognizer not exported")
def test_the_committed_export_describes_its_files():
    meta = json.load(open(os.path.join(OUT, META_FILE)))
    for f in (ONNX_FILE, WINDOWS_FILE):
        assert meta["files"][f] == {"bytes": os.path.getsize(os.path.join(OUT, f)), "sha256": sha256_file(os.path.join(OUT, f))}
    n = meta["windows"]["count"]
    assert len(meta["windows"]["clips"]) == len(meta["windows"]["starts"]) == n
    assert meta["files"][WINDOWS_FILE]["bytes"] == n * meta["feature_dim"] * 2
    rr = meta["real_to_real"]
    assert 0 <= rr["p05"] <= rr["median"] <= rr["p95"]
    assert meta["parity_max_abs"] < 1e-4
