"""HumanAct12 (ACTOR pickle layout) on a small synthetic pickle."""
import pickle

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from umcvae.data import humanact12
from umcvae.data.dataset import load_dataset
from umcvae.data.retarget import unpack_frames


def synthetic(path, n=6, T=30):
    rng = np.random.default_rng(3)
    poses, joints, ys = [], [], []
    for k in range(n):
        p = rng.normal(scale=0.3, size=(T, 72))
        # Root: Y-down world, the body upright in it = turned 180 deg about X, facing -Z there.
        p[:, :3] = Rotation.from_euler("x", 180, degrees=True).as_rotvec()
        j = np.zeros((T, 24, 3))
        j[:, 0] = np.stack([np.zeros(T), -0.9 * np.ones(T), -np.linspace(0, 1, T)], 1)  # walks
        poses.append(p), joints.append(j), ys.append(k % 12)
    with open(path, "wb") as f:
        pickle.dump({"poses": poses, "joints3D": joints, "y": ys}, f)
    return poses


def test_convert(tmp_path):
    poses = synthetic(tmp_path / "h.pkl")
    out = tmp_path / "h.npz"
    assert humanact12.main([str(tmp_path / "h.pkl"), "--out", str(out)]) == 0
    d = load_dataset(out)
    assert d.num_clips == 6 and d.action_names[1] == "walk" and d.fps == 20.0
    rot, trans = unpack_frames(d.clip(0))
    # Upright after the flip: root ~ identity; non-root joints are SMPL's own local rotations.
    np.testing.assert_allclose(rot[:, 0], np.broadcast_to(np.eye(3), (30, 3, 3)), atol=1e-5)
    want = Rotation.from_rotvec(poses[0][:, 3:6]).as_matrix()
    np.testing.assert_allclose(rot[:, 1], want, atol=1e-5)
    # Walked 1 m along -Z in the Y-down world = +Z (forward) after the flip; Y relative to frame 0.
    assert trans[-1, 2] == pytest.approx(d.translation_scale, rel=1e-4)
    np.testing.assert_allclose(trans[:, 1], 0.0, atol=1e-6)


def test_bad_pickle(tmp_path):
    with open(tmp_path / "bad.pkl", "wb") as f:
        pickle.dump({"poses": []}, f)
    with pytest.raises(ValueError, match="poses, joints3D, y"):
        humanact12.convert(tmp_path / "bad.pkl")
    assert humanact12.main([str(tmp_path / "absent.pkl")]) == 2
