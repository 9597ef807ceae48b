"""umcvae.bank: windows, farthest-point choice, the bank file; umcvae.sample's filmstrip."""
import numpy as np
import pytest
import torch

from umcvae.bank import (BANK_KEYS, build_bank, cut_windows, farthest_point_order, film_parameters, kmeans_medoids,
                         load_bank, main, save_bank, sequence_means, window_starts)
from umcvae.model import ModelConfig, UMCVAE
from umcvae.train_utils.data import load_clips
from umcvae.train_utils.synthetic import make_synthetic_dataset

torch.set_num_threads(1)


@pytest.fixture(scope="module")
def clips(tmp_path_factory):
    path = str(tmp_path_factory.mktemp("bank") / "synthetic.npz")
    make_synthetic_dataset(path, clips_per_action=6)
    return load_clips(path, "train")


def small_model(**kw):
    torch.manual_seed(0)
    return UMCVAE(ModelConfig(num_actions=3, aawe_node_channels=(6, 8, 6), gagcn_gating_hidden=16,
                              aawe_temporal_channels=32, **kw)).eval()


def test_window_starts_cover_the_clip():
    assert window_starts(30, 64, 16).tolist() == [0]
    assert window_starts(64, 64, 16).tolist() == [0]
    assert window_starts(100, 64, 16).tolist() == [0, 16, 32, 36]


def test_farthest_point_order_starts_at_the_medoid_and_spreads():
    x = np.array([[0.0, 0], [0.1, 0], [5, 5], [-5, -5], [0.05, 0.02]])
    order = farthest_point_order(x, 3)
    assert order[0] in (0, 1, 4)
    assert set(order[1:]) == {2, 3}
    assert len(farthest_point_order(x, 10)) == 5


def test_kmeans_medoids_pick_one_typical_row_per_mode():
    rng = np.random.default_rng(0)
    modes = np.array([[0.0, 0.0], [10.0, 0.0], [0.0, 10.0]])
    x = np.concatenate([m + rng.normal(0, 0.3, (40, 2)) for m in modes] + [np.array([[30.0, 30.0]])])
    picked = kmeans_medoids(x, 4)
    assert len(set(picked.tolist())) == 4
    near = [np.linalg.norm(x[picked] - m, axis=1).min() for m in modes]
    assert max(near) < 0.5  # one row close to the centre of each mode...
    fps = farthest_point_order(x, 4)
    assert 120 in fps.tolist()  # ...where farthest-point sampling takes the outlier early
    assert len(kmeans_medoids(x[:3], 10)) == 3


def test_bank_per_group_limit_and_labels(clips, tmp_path):
    bank = build_bank(small_model(), clips, per_group=2, stride=16)
    groups = {}
    for a, s in zip(bank["action"], bank["style"]):
        groups[(a, s)] = groups.get((a, s), 0) + 1
    assert max(groups.values()) <= 2
    assert set(bank["action"]) == {0, 1, 2}
    assert bank["film"].shape == (len(bank["action"]), 512) and bank["film"].dtype == np.float32
    # each entry's clip is a training clip of the same action
    by_name = {n: a for n, a in zip(clips.name, clips.action)}
    assert all(by_name[c] == a for c, a in zip(bank["clip"], bank["action"]))
    path = str(tmp_path / "bank.npz")
    save_bank(bank, path)
    loaded = load_bank(path)
    assert set(BANK_KEYS) <= set(loaded) and np.array_equal(loaded["film"], bank["film"])


def test_sequence_means_average_each_clips_windows():
    film = np.array([[1.0, 2.0], [3.0, 4.0], [10.0, 0.0], [5.0, 5.0], [7.0, 9.0]], np.float32)
    clip_idx = np.array([4, 4, 7, 9, 9])
    means, which = sequence_means(film, clip_idx)
    assert which.tolist() == [4, 7, 9]
    assert np.allclose(means, [[2.0, 3.0], [10.0, 0.0], [6.0, 7.0]])


def test_sequence_bank_has_one_entry_per_training_clip(clips):
    model = small_model()
    bank = build_bank(model, clips, per_group=0, stride=16, entry="sequence")
    assert sorted(bank["clip"].tolist()) == sorted(np.asarray(clips.name).astype(str).tolist())
    assert (bank["window_start"] == -1).all()
    by_name = {str(n): (a, s) for n, a, s in zip(clips.name, clips.action, clips.style)}
    assert all(by_name[c] == (a, s) for c, a, s in zip(bank["clip"], bank["action"], bank["style"]))
    # the entry of a clip is the mean of its windows' FiLM parameters, recomputed independently
    c = int(np.argmax(clips.length))
    idx, starts = cut_windows(clips, model.cfg.window_frames, 16)
    own = film_parameters(model, clips, idx[idx == c], starts[idx == c]).mean(0)
    row = bank["clip"].tolist().index(str(clips.name[c]))
    assert np.allclose(bank["film"][row], own, atol=1e-5)
    capped = build_bank(model, clips, per_group=1, stride=16, entry="sequence")
    assert len(capped["film"]) == len({(a, s) for a, s in zip(clips.action, clips.style)})
    with pytest.raises(ValueError, match="entry"):
        build_bank(model, clips, entry="frame")


def test_bias_ablation_bank_has_gamma_one(clips):
    bank = build_bank(small_model(modulation="bias"), clips)
    assert len(bank["film"]) == 3
    assert np.allclose(bank["film"][:, :256], 1.0)


def test_cli_builds_bank_and_sample_image(clips, tmp_path):
    from umcvae.sample import draw_filmstrip, generate
    model = small_model()
    ckpt = tmp_path / "model.pt"
    cfg = {"model": model.cfg.to_dict(), "train": {"dataset": clips_path(clips, tmp_path)}}
    torch.save({"config": cfg, "model": model.state_dict()}, ckpt)
    out = tmp_path / "bank.npz"
    assert main(["--checkpoint", str(ckpt), "--out", str(out), "--per-group", "3"]) == 0
    bank = load_bank(str(out))
    motion, rows = generate(model, bank, 1, n=2, frames=40, seed=0)
    assert motion.shape == (2, 40, 147) and (bank["action"][rows] == 1).all()
    joints = np.zeros((2, 40, 24, 3))
    joints[..., 1] = np.linspace(0, 1.7, 24)[None, None]
    png = tmp_path / "strip.png"
    draw_filmstrip(joints, str(png), "test", ["a", "b"], columns=4)
    assert png.stat().st_size > 1000


def clips_path(clips, tmp_path):
    """Write the clips back into a dataset file (the CLI reads the checkpoint's dataset path)."""
    path = str(tmp_path / "ds.npz")
    np.savez(path, frames=clips.frames.numpy(), clip_start=clips.start, clip_length=clips.length,
             action=clips.action, style=clips.style, action_names=np.asarray(clips.action_names),
             style_names=np.asarray(clips.style_names), clip_name=clips.name,
             split=np.zeros(len(clips), np.int8), fps=20, translation_scale=1.0,
             mirror_action=np.arange(len(clips.action_names)))
    return path
