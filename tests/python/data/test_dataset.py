"""Dataset file: writing (atomic, exact keys), loading, helpful errors."""
import numpy as np
import pytest

from umcvae.data.dataset import KEYS, DatasetError, load_dataset
from umcvae.data.prepare import write_npz_atomic


def small_arrays(n_clips=4, length=5):
    rng = np.random.default_rng(0)
    frames = rng.normal(size=(n_clips * length, 147)).astype(np.float32)
    return dict(
        frames=frames, clip_start=np.arange(n_clips, dtype=np.int64) * length,
        clip_length=np.full(n_clips, length, np.int64), action=np.array([0, 1, 1, 0][:n_clips]),
        style=np.zeros(n_clips, np.int64), action_names=np.array(["walk-left", "walk-right"]),
        style_names=np.array(["normal"]), clip_name=np.array([f"c{k}" for k in range(n_clips)]),
        split=np.array([0, 0, 1, 0][:n_clips], np.int8), fps=np.array(20.0),
        translation_scale=np.array(0.99), mirror_action=np.array([1, 0]))


def test_round_trip(tmp_path):
    a = small_arrays()
    path = tmp_path / "d.npz"
    write_npz_atomic(path, **a)
    assert sorted(np.load(path).files) == sorted(KEYS)
    assert [p.name for p in tmp_path.iterdir()] == ["d.npz"]  # no temporary left behind
    d = load_dataset(path)
    assert d.num_clips == 4 and d.num_actions == 2 and d.fps == 20.0
    assert d.clips("train").tolist() == [0, 1, 3] and d.clips("test").tolist() == [2]
    assert d.clips().tolist() == [0, 1, 2, 3]
    np.testing.assert_array_equal(d.clip(2), a["frames"][10:15])
    got = [(i, f.shape, act) for i, f, act, _ in d.iter_clips("test")]
    assert got == [(2, (5, 147), 1)]
    assert d.action_names == ["walk-left", "walk-right"] and d.translation_scale == 0.99


def test_errors(tmp_path):
    with pytest.raises(DatasetError, match="umcvae.data.prepare"):
        load_dataset(tmp_path / "absent.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(DatasetError, match="cannot read"):
        load_dataset(tmp_path / "junk.npz")
    a = small_arrays()
    del a["mirror_action"]
    write_npz_atomic(tmp_path / "nokey.npz", **a)
    with pytest.raises(DatasetError, match="missing keys.*mirror_action"):
        load_dataset(tmp_path / "nokey.npz")
    for key, value, msg in (("frames", np.zeros((20, 146), np.float32), r"\[F, 147\]"),
                            ("clip_length", np.array([5, 5, 5, 6]), "outside frames"),
                            ("action", np.array([0, 1, 2, 0]), "action indices"),
                            ("split", np.array([0, 2, 1, 0], np.int8), "split"),
                            ("style", np.zeros(3, np.int64), "shape")):
        a = small_arrays()
        a[key] = value
        write_npz_atomic(tmp_path / f"{key}.npz", **a)
        with pytest.raises(DatasetError, match=msg):
            load_dataset(tmp_path / f"{key}.npz")
